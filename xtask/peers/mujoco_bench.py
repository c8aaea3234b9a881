"""Times MuJoCo's passive simulation of a URDF arm (visual and collision
geometry stripped, no contacts): RK4 and Euler at a given step, through the
native multi-step `rollout` (no Python per step). Best of REPEATS runs of
STEPS steps each; prints one JSON line.
Usage: PEERS/bin/python mujoco_bench.py ROBOT.urdf [dt=0.0025] [STEPS=40000] [REPEATS=5]

Adapted from the project's original peer harness (2026-12): same model
preparation and timing, machine-readable output. Run by `cargo xtask bench`,
never by the build or the tests."""
import json
import re
import sys
import tempfile
import time

import mujoco
import numpy as np
from mujoco import rollout

urdf = open(sys.argv[1]).read()
dt = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0025
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 40000
repeats = int(sys.argv[4]) if len(sys.argv) > 4 else 5
urdf = re.sub(r"<visual>.*?</visual>", "", urdf, flags=re.S)
urdf = re.sub(r"<collision>.*?</collision>", "", urdf, flags=re.S)
with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
    f.write(urdf)
m = mujoco.MjModel.from_xml_path(f.name)
m.opt.timestep = dt
result = {"mujoco": mujoco.__version__, "dt": dt, "nq": int(m.nq), "steps": steps, "repeats": repeats}
for name, integ in [("rk4", mujoco.mjtIntegrator.mjINT_RK4), ("euler", mujoco.mjtIntegrator.mjINT_EULER)]:
    m.opt.integrator = integ
    d = mujoco.MjData(m)
    mujoco.mj_resetData(m, d)
    d.qpos[:] = 0.3
    kind = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros(mujoco.mj_stateSize(m, kind))
    mujoco.mj_getState(m, d, state, kind)
    ctrl = np.zeros((1, steps, m.nu))
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        rollout.rollout(m, d, state[None, :], ctrl, nstep=steps)
        best = min(best, (time.perf_counter() - t0) / steps)
    result[name + "_ns"] = best * 1e9
print(json.dumps(result))
