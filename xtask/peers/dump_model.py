"""Dumps a Pinocchio model (from URDF) as plain text for pinocchio_bench.cpp:
one joint per line,
    parent type  R(9, row-major) p(3)  mass lever(3) I(6: xx xy yy xz yz zz)
Usage: PEERS/bin/python dump_model.py ROBOT.urdf OUT.txt

Adapted from the project's original peer harness (2026-12); run by
`cargo xtask bench`, never by the build or the tests."""
import sys

import pinocchio as pin

m = pin.buildModelFromUrdf(sys.argv[1])
with open(sys.argv[2], "w") as out:
    for i in range(1, m.njoints):
        j = m.joints[i]
        s = j.shortname()
        if s.startswith("JointModelRUB"):
            s = "JointModelR" + s[-1]  # continuous -> plain revolute (angle coordinate)
        if s == "JointModelPrismaticUnaligned":
            ax = j.extract().axis
            s = "PU %s %s %s" % tuple(str(float(x)) for x in ax)
        M = m.jointPlacements[i]
        In = m.inertias[i]
        I = In.inertia
        vals = (
            [m.parents[i], s]
            + list(M.rotation.reshape(-1))
            + list(M.translation)
            + [In.mass]
            + list(In.lever)
            + [I[0, 0], I[0, 1], I[1, 1], I[0, 2], I[1, 2], I[2, 2]]
        )
        out.write(" ".join(v if isinstance(v, str) else str(float(v)) if i > 0 else str(v) for i, v in enumerate(vals)) + "\n")
