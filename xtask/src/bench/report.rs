//! The report of `cargo xtask bench`: pairs every armctl benchmark with the
//! peer measured in the same round (Pinocchio for `ROBOT/kernel`, MuJoCo for
//! the closed loop and the plant step, the in-run `…peer…` benchmark of the
//! same group otherwise), takes medians over rounds (of the per-round
//! ratios for ratios), checks issue 14's targets, and writes
//! `REPORT.md` and `summary.json`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde_json::{json, Value};

use super::cargo_bench::BenchBinary;
use super::machine::Machine;
use super::peers::{MujocoRun, Peers, PinocchioRun, MUJOCO_DT, MUJOCO_ROBOTS, PINOCCHIO_ROBOTS};

/// One round: armctl medians and the peers measured just before them.
#[derive(Debug, Clone, Default)]
pub(crate) struct Round {
    pub armctl: BTreeMap<String, f64>,
    pub pinocchio: BTreeMap<String, PinocchioRun>,
    pub mujoco: BTreeMap<String, MujocoRun>,
}

/// What a benchmark is compared with.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PeerComparison {
    /// `Pinocchio rnea`, `MuJoCo RK4 real-time factor`, or an in-run benchmark id.
    pub peer: String,
    /// Median over rounds of the peer's own number (ns; for real-time factors the RTF).
    pub peer_value: f64,
    /// Median over rounds of the per-round ratio.
    pub ratio: f64,
    pub ratios: Vec<f64>,
    /// What the ratio means.
    pub meaning: &'static str,
}

/// An issue-14 target and whether the measured value meets it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TargetCheck {
    pub text: String,
    pub met: Option<bool>,
}

/// One benchmark's line of the report.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Row {
    pub package: String,
    pub binary: String,
    pub id: String,
    pub median_ns: f64,
    pub rounds_ns: Vec<f64>,
    pub peer: Option<PeerComparison>,
    pub target: Option<TargetCheck>,
}

/// Everything the report says.
pub(crate) struct Summary {
    pub machine: Machine,
    pub peers: String,
    pub peer_details: Vec<(String, String)>,
    pub rows: Vec<Row>,
    pub failures: Vec<String>,
}

pub(crate) fn median(xs: &[f64]) -> f64 {
    let mut v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The Pinocchio kernel measured against armctl's `kernel` benchmark.
fn pinocchio_kernel(kernel: &str) -> Option<&'static str> {
    Some(match kernel {
        "rnea" => "rnea",
        "aba" => "aba",
        "crba" => "crba",
        "fk" => "fk",
        "jacobian" => "jac",
        _ => return None,
    })
}

/// Pairs `id` with its peer over the rounds.
fn compare(id: &str, rounds: &[Round], ids: &[String]) -> Option<PeerComparison> {
    let per_round = |f: &dyn Fn(&Round) -> Option<(f64, f64)>| -> (Vec<f64>, Vec<f64>) {
        rounds.iter().filter_map(f).unzip()
    };
    let (group, name) = id.split_once('/').unwrap_or((id, ""));
    if PINOCCHIO_ROBOTS.contains(&group) {
        let k = pinocchio_kernel(name)?;
        let (ratios, peer): (Vec<f64>, Vec<f64>) = per_round(&|r| {
            let ours = r.armctl.get(id)?;
            let theirs = r.pinocchio.get(group)?.get(k)?;
            Some((ours / theirs, *theirs))
        });
        return (!ratios.is_empty()).then(|| PeerComparison {
            peer: format!(
                "Pinocchio {}",
                if k == "jac" { "computeJointJacobians" } else { k }
            ),
            peer_value: median(&peer),
            ratio: median(&ratios),
            ratios,
            meaning: "armctl time / Pinocchio time (lower is better)",
        });
    }
    if MUJOCO_ROBOTS.contains(&name) && (group == "closed_loop_1s" || group == "plant_rk4_100_steps") {
        let closed = group == "closed_loop_1s";
        let (ratios, peer): (Vec<f64>, Vec<f64>) = per_round(&|r| {
            let ours = r.armctl.get(id)?;
            let step = r.mujoco.get(name)?.rk4_ns;
            if closed {
                // one simulated second per iteration: RTF = 1 s / wall time
                let rtf = 1e9 / ours;
                let mujoco_rtf = MUJOCO_DT * 1e9 / step;
                Some((rtf / mujoco_rtf, mujoco_rtf))
            } else {
                Some((ours / (100.0 * step), 100.0 * step))
            }
        });
        return (!ratios.is_empty()).then(|| PeerComparison {
            peer: if closed {
                format!("MuJoCo passive RK4 real-time factor ({name}, dt {MUJOCO_DT} s)")
            } else {
                format!("100 MuJoCo RK4 steps ({name})")
            },
            peer_value: median(&peer),
            ratio: median(&ratios),
            ratios,
            meaning: if closed {
                "armctl real-time factor / MuJoCo's (higher is better)"
            } else {
                "armctl time / MuJoCo time (lower is better)"
            },
        });
    }
    // The regressors (`benches/regressor.rs`, `regressor/ROBOT/KERNEL`)
    // against one RNEA on the same states in the same binary and round.
    if group == "regressor" {
        let (robot, kernel) = name.split_once('/')?;
        if kernel == "rnea" {
            return None;
        }
        let rnea_id = format!("regressor/{robot}/rnea");
        let (ratios, peer): (Vec<f64>, Vec<f64>) = per_round(&|r| {
            let ours = r.armctl.get(id)?;
            let theirs = r.armctl.get(&rnea_id)?;
            Some((ours / theirs, *theirs))
        });
        return (!ratios.is_empty()).then(|| PeerComparison {
            peer: rnea_id.clone(),
            peer_value: median(&peer),
            ratio: median(&ratios),
            ratios,
            meaning: "time / one RNEA's time on the same states",
        });
    }
    // In-run peer: the first benchmark of the same group named `…peer…`.
    if id.to_lowercase().contains("peer") {
        return None;
    }
    let peer_id = ids
        .iter()
        .find(|p| p.split_once('/').map(|(g, _)| g) == Some(group) && p.to_lowercase().contains("peer"))?;
    let (ratios, peer): (Vec<f64>, Vec<f64>) = per_round(&|r| {
        let ours = r.armctl.get(id)?;
        let theirs = r.armctl.get(peer_id)?;
        Some((ours / theirs, *theirs))
    });
    (!ratios.is_empty()).then(|| PeerComparison {
        peer: peer_id.clone(),
        peer_value: median(&peer),
        ratio: median(&ratios),
        ratios,
        meaning: "time / in-run peer's time",
    })
}

/// Issue 14's targets.
fn target(id: &str, median_ns: f64, peer: Option<&PeerComparison>) -> Option<TargetCheck> {
    let (group, name) = id.split_once('/').unwrap_or((id, ""));
    let at_most = |bound: f64, what: &str| {
        Some(TargetCheck {
            text: format!("{what} ≤ {bound}"),
            met: peer.map(|p| p.ratio <= bound),
        })
    };
    if PINOCCHIO_ROBOTS.contains(&group) {
        return match name {
            "rnea" => at_most(0.35, "× Pinocchio"),
            "aba" => at_most(0.45, "× Pinocchio"),
            "crba" => at_most(0.70, "× Pinocchio"),
            "fk" => at_most(0.50, "× Pinocchio"),
            "jacobian" => at_most(0.50, "× Pinocchio"),
            _ => None,
        };
    }
    match id {
        "closed_loop_1s/ur5" | "closed_loop_1s/puma560" => Some(TargetCheck {
            text: "≥ 3 × MuJoCo's real-time factor".into(),
            met: peer.map(|p| p.ratio >= 3.0),
        }),
        "siso_p4/fixed_cov_default" => Some(TargetCheck {
            text: "≤ 40 ns".into(),
            met: Some(median_ns <= 40.0),
        }),
        "block_19x6/structured_fixed_cov" => at_most(1.2, "× six textbook p = 6 updates"),
        "regressor/ur5/torque_regressor" | "regressor/panda/torque_regressor" => at_most(2.0, "× one RNEA"),
        _ => None,
    }
}

/// Builds the rows from the rounds.
pub(crate) fn summarise(
    machine: &Machine,
    peers: &Peers,
    benches: &[(BenchBinary, Vec<String>)],
    rounds: &[Round],
    failures: &[String],
) -> Summary {
    let mut rows = Vec::new();
    for (b, ids) in benches {
        for id in ids {
            let rounds_ns: Vec<f64> = rounds.iter().filter_map(|r| r.armctl.get(id).copied()).collect();
            let median_ns = median(&rounds_ns);
            let peer = compare(id, rounds, ids);
            let target = target(id, median_ns, peer.as_ref());
            rows.push(Row {
                package: b.package.clone(),
                binary: b.name.clone(),
                id: id.clone(),
                median_ns,
                rounds_ns,
                peer,
                target,
            });
        }
    }
    let mut peer_details = Vec::new();
    if let (Some(v), Some(_)) = (&peers.pinocchio_version, &peers.harness) {
        peer_details.push((
            format!("Pinocchio {v}"),
            format!(
                "xtask/peers/pinocchio_bench.cpp, {}; median of {} batches of {} calls over 256 random states",
                peers.harness_info.clone().unwrap_or_else(|| "g++ -O3 -march=native".into()),
                if machine.options.contains("--quick") { 7 } else { 15 },
                if machine.options.contains("--quick") { 5000 } else { 20000 },
            ),
        ));
    }
    if let Some(v) = &peers.mujoco_version {
        peer_details.push((
            format!("MuJoCo {v}"),
            format!(
                "xtask/peers/mujoco_bench.py: passive RK4 at {MUJOCO_DT} s, native rollout, best of repeats; UR5 from the bundled URDF, PUMA 560 exported from robots::puma560()"
            ),
        ));
    }
    Summary {
        machine: machine.clone(),
        peers: peers.describe(),
        peer_details,
        rows,
        failures: failures.to_vec(),
    }
}

fn fmt_ns(ns: f64) -> String {
    if !ns.is_finite() {
        "—".into()
    } else if ns >= 1e6 {
        format!("{:.2} ms", ns / 1e6)
    } else if ns >= 1e3 {
        format!("{:.2} µs", ns / 1e3)
    } else {
        format!("{ns:.1} ns")
    }
}

fn fmt_peer(row: &Row) -> (String, String, String) {
    match &row.peer {
        None => ("—".into(), "—".into(), "—".into()),
        Some(p) => {
            let value = if p.meaning.contains("real-time factor") {
                format!("{:.0}× real time", p.peer_value)
            } else {
                fmt_ns(p.peer_value)
            };
            let rounds: Vec<String> = p.ratios.iter().map(|r| format!("{r:.2}")).collect();
            (
                format!("{} ({value})", p.peer),
                format!("**{:.2}**", p.ratio),
                rounds.join(", "),
            )
        }
    }
}

fn fmt_target(row: &Row) -> String {
    match &row.target {
        None => String::new(),
        Some(t) => format!(
            "{} {}",
            t.text,
            match t.met {
                Some(true) => "met",
                Some(false) => "**missed**",
                None => "(no peer)",
            }
        ),
    }
}

/// REPORT.md.
pub(crate) fn markdown(s: &Summary) -> String {
    let m = &s.machine;
    let mut o = String::new();
    let _ = writeln!(o, "# armctl benchmarks (`cargo xtask bench`)\n");
    let _ = writeln!(
        o,
        "{} · commit {} · {} · {:.0} s\n",
        m.date, m.commit, m.options, m.seconds
    );
    let _ = writeln!(o, "## Machine\n");
    let _ = writeln!(o, "- CPU: {} ({} cores visible)", m.cpu, m.cores);
    let _ = writeln!(
        o,
        "- load average (1, 5, 15 min): {} when measuring started (after the build), {} at the end",
        m.load_start, m.load_end
    );
    if m.loaded() {
        let _ = writeln!(
            o,
            "- **warning: other processes were using the CPU when measuring started — absolute times are inflated and ratios scatter; rerun on a quiet machine**"
        );
    }
    let _ = writeln!(
        o,
        "- compiler: {}; profile {}{}",
        m.rustc,
        m.profile,
        if m.native {
            "; RUSTFLAGS -C target-cpu=native"
        } else {
            ""
        }
    );
    let _ = writeln!(
        o,
        "- build against the peer: {}",
        if m.native {
            "armctl and the Pinocchio harness both built for this CPU (target-cpu=native / -march=native): like for like"
        } else {
            "armctl for generic x86-64 (SSE2, no FMA: what a default `cargo build` gives), the Pinocchio harness -march=native: not like for like, in Pinocchio's favour; `cargo xtask bench --native` measures the like-for-like build"
        }
    );
    let _ = writeln!(o, "\n## Peers\n\n{}\n", s.peers);
    for (name, how) in &s.peer_details {
        let _ = writeln!(o, "- {name}: {how}");
    }
    let _ = writeln!(
        o,
        "\nMethod: per round, each peer runs immediately before the armctl benchmarks it is compared with; criterion medians (warm-up, then fixed measurement time); ratios are per round, the table gives their median over rounds.\n"
    );
    let targets: Vec<&Row> = s.rows.iter().filter(|r| r.target.is_some()).collect();
    if !targets.is_empty() {
        let _ = writeln!(o, "## Targets (issue 14)\n");
        let _ = writeln!(
            o,
            "| benchmark | armctl | compared with | ratio | per round | target |"
        );
        let _ = writeln!(o, "|---|---|---|---|---|---|");
        for r in targets {
            let (peer, ratio, rounds) = fmt_peer(r);
            let _ = writeln!(
                o,
                "| `{}` | {} | {peer} | {ratio} | {rounds} | {} |",
                r.id,
                fmt_ns(r.median_ns),
                fmt_target(r)
            );
        }
        o.push('\n');
    }
    let mut by_binary: BTreeMap<(String, String), Vec<&Row>> = BTreeMap::new();
    for r in &s.rows {
        by_binary
            .entry((r.package.clone(), r.binary.clone()))
            .or_default()
            .push(r);
    }
    for ((package, binary), rows) in by_binary {
        let _ = writeln!(o, "## {package} — `{binary}`\n");
        let _ = writeln!(
            o,
            "| benchmark | median | per round | compared with | ratio | per round |"
        );
        let _ = writeln!(o, "|---|---|---|---|---|---|");
        for r in rows {
            let (peer, ratio, rounds) = fmt_peer(r);
            let per: Vec<String> = r.rounds_ns.iter().map(|x| fmt_ns(*x)).collect();
            let _ = writeln!(
                o,
                "| `{}` | {} | {} | {peer} | {ratio} | {rounds} |",
                r.id,
                fmt_ns(r.median_ns),
                per.join(", ")
            );
        }
        o.push('\n');
    }
    if !s.failures.is_empty() {
        let _ = writeln!(o, "## Failures\n");
        for f in &s.failures {
            let _ = writeln!(o, "- {f}");
        }
    }
    o
}

/// summary.json.
pub(crate) fn json(s: &Summary) -> Value {
    let m = &s.machine;
    json!({
        "schema": 1,
        "date": m.date,
        "commit": m.commit,
        "options": m.options,
        "seconds": m.seconds,
        "machine": {
            "cpu": m.cpu,
            "cores": m.cores,
            "load_average_start": m.load_start,
            "load_average_end": m.load_end,
            "cpu_busy_start": m.busy_start,
            "cpu_busy_end": m.busy_end,
            "loaded": m.loaded(),
            "rustc": m.rustc,
            "profile": m.profile,
            "target_cpu_native": m.native,
        },
        "peers": s.peers,
        "peer_details": s.peer_details.iter().map(|(a, b)| json!({"peer": a, "how": b})).collect::<Vec<_>>(),
        "benchmarks": s.rows.iter().map(|r| json!({
            "package": r.package,
            "binary": r.binary,
            "id": r.id,
            "median_ns": r.median_ns,
            "rounds_ns": r.rounds_ns,
            "peer": r.peer.as_ref().map(|p| json!({
                "peer": p.peer,
                "peer_value": p.peer_value,
                "ratio": p.ratio,
                "ratios": p.ratios,
                "meaning": p.meaning,
            })),
            "target": r.target.as_ref().map(|t| json!({"text": t.text, "met": t.met})),
        })).collect::<Vec<_>>(),
        "failures": s.failures,
    })
}

pub(crate) fn write(out: &Path, s: &Summary) -> Result<(), String> {
    let w = |name: &str, text: String| {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
    };
    w("REPORT.md", markdown(s))?;
    w(
        "summary.json",
        serde_json::to_string_pretty(&json(s)).map_err(|e| e.to_string())? + "\n",
    )
}

/// armctl's numbers (and ratios where a peer ran) on stdout.
pub(crate) fn print(s: &Summary) {
    println!("peers: {}", s.peers);
    for r in &s.rows {
        let peer = r
            .peer
            .as_ref()
            .map_or(String::new(), |p| format!("  {:.2} vs {}", p.ratio, p.peer));
        let target = r
            .target
            .as_ref()
            .map_or(String::new(), |_| format!("  [{}]", fmt_target(r)));
        println!("{:<58} {:>12}{peer}{target}", r.id, fmt_ns(r.median_ns));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn peers_are_paired_per_round_and_targets_checked() {
        let ids: Vec<String> = [
            "ur5/rnea",
            "closed_loop_1s/ur5",
            "siso_p4/textbook_nalgebra_peer",
            "siso_p4/fixed_cov_default",
        ]
        .map(String::from)
        .to_vec();
        let round = |ours: f64, pin: f64, step: f64| {
            let mut r = Round::default();
            r.armctl.insert("ur5/rnea".into(), ours);
            r.armctl.insert("closed_loop_1s/ur5".into(), 1e9 / 600.0); // 600× real time
            r.armctl.insert("siso_p4/textbook_nalgebra_peer".into(), 50.0);
            r.armctl.insert("siso_p4/fixed_cov_default".into(), 45.0);
            r.pinocchio.insert(
                "ur5".into(),
                ["rnea", "aba", "crba", "fk", "jac"]
                    .iter()
                    .map(|k| (k.to_string(), pin))
                    .collect(),
            );
            r.mujoco.insert(
                "ur5".into(),
                MujocoRun {
                    rk4_ns: step,
                    euler_ns: step / 4.0,
                },
            );
            r
        };
        // MuJoCo at 12.5 µs per 2.5 ms step: 200× real time.
        let rounds = [
            round(300.0, 1000.0, 12_500.0),
            round(400.0, 1000.0, 12_500.0),
            round(330.0, 1100.0, 12_500.0),
        ];
        let p = compare("ur5/rnea", &rounds, &ids).unwrap();
        assert_eq!(p.ratios, [0.3, 0.4, 0.3]);
        assert_eq!(p.ratio, 0.3);
        assert_eq!(p.peer_value, 1000.0);
        assert_eq!(target("ur5/rnea", 330.0, Some(&p)).unwrap().met, Some(true));
        let c = compare("closed_loop_1s/ur5", &rounds, &ids).unwrap();
        assert!((c.ratio - 3.0).abs() < 1e-12 && (c.peer_value - 200.0).abs() < 1e-9);
        assert_eq!(
            target("closed_loop_1s/ur5", 0.0, Some(&c)).unwrap().met,
            Some(true)
        );
        let s = compare("siso_p4/fixed_cov_default", &rounds, &ids).unwrap();
        assert_eq!(
            (s.peer.as_str(), s.ratio),
            ("siso_p4/textbook_nalgebra_peer", 0.9)
        );
        assert_eq!(
            target("siso_p4/fixed_cov_default", 45.0, Some(&s)).unwrap().met,
            Some(false)
        );
        assert!(compare("siso_p4/textbook_nalgebra_peer", &rounds, &ids).is_none());
        // Without the peers: no ratio, the target says so.
        let bare: Vec<Round> = rounds
            .iter()
            .map(|r| Round {
                armctl: r.armctl.clone(),
                ..Round::default()
            })
            .collect();
        assert!(compare("ur5/rnea", &bare, &ids).is_none());
        assert_eq!(target("ur5/rnea", 330.0, None).unwrap().met, None);
    }

    #[test]
    fn regressors_are_paired_with_the_rnea_of_their_round() {
        let ids: Vec<String> = [
            "regressor/ur5/rnea",
            "regressor/ur5/torque_regressor",
            "regressor/panda/rnea",
            "regressor/panda/torque_regressor",
        ]
        .map(String::from)
        .to_vec();
        let round = |rnea: f64, reg: f64| {
            let mut r = Round::default();
            for robot in ["ur5", "panda"] {
                r.armctl.insert(format!("regressor/{robot}/rnea"), rnea);
                r.armctl
                    .insert(format!("regressor/{robot}/torque_regressor"), reg);
            }
            r
        };
        let rounds = [round(100.0, 150.0), round(200.0, 500.0), round(100.0, 180.0)];
        let p = compare("regressor/panda/torque_regressor", &rounds, &ids).unwrap();
        assert_eq!(p.peer, "regressor/panda/rnea");
        assert_eq!(p.ratios, [1.5, 2.5, 1.8]);
        assert_eq!(p.ratio, 1.8);
        let t = target("regressor/panda/torque_regressor", 180.0, Some(&p)).unwrap();
        assert_eq!(t.met, Some(true));
        let worse = compare("regressor/ur5/torque_regressor", &[round(100.0, 250.0)], &ids).unwrap();
        let t = target("regressor/ur5/torque_regressor", 250.0, Some(&worse)).unwrap();
        assert_eq!(t.met, Some(false));
        assert!(compare("regressor/ur5/rnea", &rounds, &ids).is_none());
    }
}
