//! The peers of `cargo xtask bench`: the virtualenv at `$ARMCTL_PEERS`
//! (default `~/.cache/armctl-peers`, set up by `xtask/peers/setup.sh`),
//! Pinocchio's C++ kernels through the harness built from
//! `xtask/peers/pinocchio_bench.cpp`, and MuJoCo's passive RK4 step through
//! `xtask/peers/mujoco_bench.py`. Absent peers are reported, never required.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use armctl_dynamics::{robots, JointType, Model};

/// Robots whose dynamics benchmarks (`ROBOT/kernel`) have a Pinocchio peer.
pub(crate) const PINOCCHIO_ROBOTS: [&str; 2] = ["ur5", "panda"];
/// Robots of the closed-loop benchmarks (`closed_loop_1s/ROBOT`) with a MuJoCo peer.
pub(crate) const MUJOCO_ROBOTS: [&str; 2] = ["ur5", "puma560"];
/// The plant step of the closed-loop benchmark (s), MuJoCo's `timestep`.
pub(crate) const MUJOCO_DT: f64 = 0.0025;

/// Pinocchio's median ns per call, by kernel (`rnea`, `aba`, `crba`, `fk`, `jac`).
pub(crate) type PinocchioRun = BTreeMap<String, f64>;

/// MuJoCo's best ns per passive step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MujocoRun {
    pub rk4_ns: f64,
    pub euler_ns: f64,
}

/// What was found, and how to run it.
#[derive(Debug, Clone)]
pub(crate) struct Peers {
    pub dir: Option<PathBuf>,
    pub python: Option<PathBuf>,
    pub harness: Option<PathBuf>,
    pub pinocchio_version: Option<String>,
    pub mujoco_version: Option<String>,
    /// Compiler and flags of the harness (from its `.info` file).
    pub harness_info: Option<String>,
    /// Why a peer is missing (one line each).
    pub notes: Vec<String>,
    /// Pinocchio model dumps, by robot.
    models: BTreeMap<String, PathBuf>,
    /// URDFs for MuJoCo, by robot.
    urdfs: BTreeMap<String, PathBuf>,
    scripts: PathBuf,
    quick: bool,
}

impl Peers {
    pub(crate) fn disabled() -> Peers {
        Peers {
            dir: None,
            python: None,
            harness: None,
            pinocchio_version: None,
            mujoco_version: None,
            harness_info: None,
            notes: vec!["peers disabled (--no-peers)".into()],
            models: BTreeMap::new(),
            urdfs: BTreeMap::new(),
            scripts: PathBuf::new(),
            quick: false,
        }
    }

    /// The peers' directory: `$ARMCTL_PEERS`, else `$XDG_CACHE_HOME/armctl-peers`,
    /// else `~/.cache/armctl-peers`.
    pub(crate) fn location() -> Option<PathBuf> {
        if let Some(p) = std::env::var_os("ARMCTL_PEERS").filter(|p| !p.is_empty()) {
            return Some(PathBuf::from(p));
        }
        if let Some(x) = std::env::var_os("XDG_CACHE_HOME").filter(|p| !p.is_empty()) {
            return Some(PathBuf::from(x).join("armctl-peers"));
        }
        std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache/armctl-peers"))
    }

    /// Looks for the virtualenv, Pinocchio, MuJoCo and the harness (building
    /// the harness with `xtask/peers/setup.sh harness` if it is missing or
    /// older than its source), and prepares the models they read in `work`.
    pub(crate) fn detect(root: &Path, work: &Path, quick: bool) -> Peers {
        let mut p = Peers::disabled();
        p.notes.clear();
        p.quick = quick;
        p.scripts = root.join("xtask/peers");
        let Some(dir) = Peers::location() else {
            p.notes
                .push("no peer location ($ARMCTL_PEERS and $HOME unset)".into());
            return p;
        };
        p.dir = Some(dir.clone());
        let python = dir.join("bin/python");
        if !python.is_file() {
            p.notes.push(format!(
                "no virtualenv at {} (install: bash xtask/peers/setup.sh)",
                dir.display()
            ));
            return p;
        }
        p.python = Some(python.clone());
        p.pinocchio_version = module_version(&python, "pinocchio");
        p.mujoco_version = module_version(&python, "mujoco");
        if let Err(e) = std::fs::create_dir_all(work) {
            p.notes.push(format!("{}: {e}", work.display()));
            return p;
        }
        if p.pinocchio_version.is_some() {
            p.harness = p.prepare_harness(&dir, root);
            for robot in PINOCCHIO_ROBOTS {
                let urdf = root.join(format!("crates/armctl-dynamics/urdf/{robot}.urdf"));
                let model = work.join(format!("{robot}.model"));
                let ok = Command::new(&python)
                    .arg(p.scripts.join("dump_model.py"))
                    .arg(&urdf)
                    .arg(&model)
                    .stdout(Stdio::null())
                    .status()
                    .is_ok_and(|s| s.success());
                if ok {
                    p.models.insert(robot.into(), model);
                } else {
                    p.notes
                        .push(format!("dump_model.py failed on {}", urdf.display()));
                }
            }
        } else {
            p.notes
                .push(format!("Pinocchio not importable by {}", python.display()));
        }
        if p.mujoco_version.is_some() {
            p.urdfs
                .insert("ur5".into(), root.join("crates/armctl-dynamics/urdf/ur5.urdf"));
            let puma = work.join("puma560.urdf");
            match std::fs::write(&puma, urdf_of(&robots::puma560())) {
                Ok(()) => {
                    p.urdfs.insert("puma560".into(), puma);
                }
                Err(e) => p.notes.push(format!("{}: {e}", puma.display())),
            }
        } else {
            p.notes
                .push(format!("MuJoCo not importable by {}", python.display()));
        }
        p
    }

    fn prepare_harness(&mut self, dir: &Path, root: &Path) -> Option<PathBuf> {
        let exe = dir.join("armctl_pinocchio_bench");
        let src = self.scripts.join("pinocchio_bench.cpp");
        let installed = std::fs::read(dir.join("armctl_pinocchio_bench.cpp")).ok();
        let current = std::fs::read(&src).ok();
        if !exe.is_file() || installed != current {
            eprintln!(
                "xtask bench: building the Pinocchio harness (bash xtask/peers/setup.sh harness; a few minutes)"
            );
            let ok = Command::new("bash")
                .arg(self.scripts.join("setup.sh"))
                .arg("harness")
                .env("ARMCTL_PEERS", dir)
                .current_dir(root)
                .status()
                .is_ok_and(|s| s.success());
            if !ok {
                self.notes
                    .push("the Pinocchio harness did not build (bash xtask/peers/setup.sh harness)".into());
                return None;
            }
        }
        self.harness_info = std::fs::read_to_string(dir.join("armctl_pinocchio_bench.info"))
            .ok()
            .map(|s| s.trim().to_string());
        Some(exe)
    }

    /// One line for the console and the report.
    pub(crate) fn describe(&self) -> String {
        let mut parts = Vec::new();
        if let (Some(_), Some(v)) = (&self.harness, &self.pinocchio_version) {
            parts.push(format!("Pinocchio {v}"));
        }
        if let Some(v) = &self.mujoco_version {
            if !self.urdfs.is_empty() {
                parts.push(format!("MuJoCo {v}"));
            }
        }
        if parts.is_empty() {
            format!("absent — armctl's own numbers only ({})", self.notes.join("; "))
        } else if self.notes.is_empty() {
            parts.join(", ")
        } else {
            format!("{} ({})", parts.join(", "), self.notes.join("; "))
        }
    }

    /// Pinocchio's medians for `robot` (`Ok(None)` without the harness).
    pub(crate) fn pinocchio(&self, robot: &str) -> Result<Option<PinocchioRun>, String> {
        let (Some(exe), Some(model)) = (&self.harness, self.models.get(robot)) else {
            return Ok(None);
        };
        let (batches, calls) = if self.quick {
            ("7", "5000")
        } else {
            ("15", "20000")
        };
        let out = Command::new(exe)
            .arg(model)
            .args([batches, calls])
            .output()
            .map_err(|e| format!("{}: {e}", exe.display()))?;
        if !out.status.success() {
            return Err(String::from_utf8_lossy(&out.stderr).trim().to_string());
        }
        parse_pinocchio(&String::from_utf8_lossy(&out.stdout)).map(Some)
    }

    /// MuJoCo's passive step for `robot` (`Ok(None)` without MuJoCo).
    pub(crate) fn mujoco(&self, robot: &str) -> Result<Option<MujocoRun>, String> {
        let (Some(python), Some(urdf)) = (&self.python, self.urdfs.get(robot)) else {
            return Ok(None);
        };
        let (steps, repeats) = if self.quick {
            ("10000", "2")
        } else {
            ("40000", "5")
        };
        let out = Command::new(python)
            .arg(self.scripts.join("mujoco_bench.py"))
            .arg(urdf)
            .arg(MUJOCO_DT.to_string())
            .args([steps, repeats])
            .output()
            .map_err(|e| format!("{}: {e}", python.display()))?;
        if !out.status.success() {
            return Err(String::from_utf8_lossy(&out.stderr).trim().to_string());
        }
        let v: serde_json::Value =
            serde_json::from_slice(&out.stdout).map_err(|e| format!("mujoco_bench.py output: {e}"))?;
        match (v["rk4_ns"].as_f64(), v["euler_ns"].as_f64()) {
            (Some(rk4_ns), Some(euler_ns)) => Ok(Some(MujocoRun { rk4_ns, euler_ns })),
            _ => Err(format!("mujoco_bench.py output lacks rk4_ns/euler_ns: {v}")),
        }
    }
}

fn module_version(python: &Path, module: &str) -> Option<String> {
    let out = Command::new(python)
        .args(["-c", &format!("import {module}; print({module}.__version__)")])
        .stderr(Stdio::null())
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The harness's `rnea_ns=… rnea_min_ns=… … nq=N` line: the medians.
pub(crate) fn parse_pinocchio(text: &str) -> Result<PinocchioRun, String> {
    let mut out = BTreeMap::new();
    for tok in text.split_whitespace() {
        let Some((key, value)) = tok.split_once('=') else {
            continue;
        };
        if let Some(kernel) = key.strip_suffix("_ns").filter(|k| !k.ends_with("_min")) {
            let v: f64 = value
                .parse()
                .map_err(|_| format!("harness output: `{tok}` is not a number"))?;
            out.insert(kernel.to_string(), v);
        }
    }
    for k in ["rnea", "aba", "crba", "fk", "jac"] {
        if !out.contains_key(k) {
            return Err(format!("harness output lacks `{k}_ns`: {}", text.trim()));
        }
    }
    Ok(out)
}

/// A URDF of `model`'s rigid bodies for MuJoCo (one link per movable
/// joint, fixed frames already merged into the bodies' inertias,
/// revolute joints continuous: the simulator enforces no stops either).
/// Massless bodies get 1e-6 kg, which MuJoCo requires of moving bodies.
pub(crate) fn urdf_of(model: &Model) -> String {
    let mut s = format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"{}\">\n  <link name=\"base\"/>\n",
        model.name()
    );
    for (i, j) in model.joints().iter().enumerate() {
        let inertia = &j.inertia;
        let c = inertia.com;
        let m = inertia.inertia_com;
        s += &format!(
            "  <link name=\"body{i}\">\n    <inertial>\n      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n      \
             <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n  </link>\n",
            c.x,
            c.y,
            c.z,
            inertia.mass.max(1e-6),
            m[(0, 0)],
            m[(0, 1)],
            m[(0, 2)],
            m[(1, 1)],
            m[(1, 2)],
            m[(2, 2)],
        );
        let (kind, axis) = match j.joint_type {
            JointType::Revolute { axis } => ("continuous", axis),
            JointType::Prismatic { axis } => ("prismatic", axis),
        };
        let t = j.placement.translation.vector;
        let (r, p, y) = j.placement.rotation.euler_angles();
        let parent = j
            .parent
            .map_or_else(|| "base".to_string(), |p| format!("body{p}"));
        let limit = if kind == "prismatic" {
            format!(
                "\n    <limit lower=\"{}\" upper=\"{}\" effort=\"1e6\" velocity=\"1e6\"/>",
                j.limits.lower.max(-1e3),
                j.limits.upper.min(1e3)
            )
        } else {
            String::new()
        };
        s += &format!(
            "  <joint name=\"{}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"body{i}\"/>\n    \
             <origin xyz=\"{} {} {}\" rpy=\"{r} {p} {y}\"/>\n    <axis xyz=\"{} {} {}\"/>{limit}\n  </joint>\n",
            j.name, t.x, t.y, t.z, axis.x, axis.y, axis.z,
        );
    }
    s + "</robot>\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harness_output_is_parsed() {
        let p = parse_pinocchio(
            "rnea_ns=700.5 rnea_min_ns=690 aba_ns=1500 aba_min_ns=1400 crba_ns=300 crba_min_ns=290 fk_ns=160 \
             fk_min_ns=150 jac_ns=250 jac_min_ns=240 nq=6",
        )
        .unwrap();
        assert_eq!(p.len(), 5);
        assert_eq!(p["rnea"], 700.5);
        assert!(parse_pinocchio("rnea_ns=1 nq=6").is_err());
        assert!(parse_pinocchio("rnea_ns=x aba_ns=1 crba_ns=1 fk_ns=1 jac_ns=1").is_err());
    }

    /// The exported URDF loads back into the same dynamics (what MuJoCo
    /// simulates is the arm armctl simulates).
    #[test]
    fn exported_urdf_round_trips() {
        let puma = robots::puma560();
        let back = Model::from_urdf_str(&urdf_of(&puma)).unwrap();
        assert_eq!(back.nv(), 6);
        let q = [0.3, -0.5, 0.8, 0.2, -0.4, 0.6];
        let (mut d0, mut d1) = (puma.data(), back.data());
        let m0 = armctl_dynamics::crba(&puma, &mut d0, &q).unwrap().clone();
        let m1 = armctl_dynamics::crba(&back, &mut d1, &q).unwrap().clone();
        // Link 1 is massless in the PUMA table and 1e-6 kg in the export.
        assert!((m0 - m1).amax() < 1e-5, "M differs");
        let g0 = armctl_dynamics::gravity(&puma, &mut d0, &q).unwrap().clone();
        let g1 = armctl_dynamics::gravity(&back, &mut d1, &q).unwrap();
        assert!((g0 - g1).amax() < 1e-4, "g differs");
    }
}
