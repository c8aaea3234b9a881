//! `cargo xtask bench`: every crate's criterion benchmarks in the bench
//! profile, alternated round by round with the peers measured in the same
//! run (Pinocchio's C++ kernels, MuJoCo's passive RK4 step) when their
//! virtualenv is installed, into `target/bench/REPORT.md` and `summary.json`
//! (medians, ratios to the same-run peer, CPU model, load average, compiler).
//!
//! Pieces: `cargo_bench` (build, refuse a debug build, discover and run the
//! criterion benchmarks), `machine` (CPU, load, compiler, commit),
//! `peers` (virtualenv detection, Pinocchio harness,
//! MuJoCo, the PUMA 560 URDF MuJoCo reads), `report` (pairing, targets,
//! REPORT.md, summary.json). How to read the report: `docs/performance.md`.

mod cargo_bench;
mod machine;
mod peers;
mod report;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use cargo_bench::{BenchBinary, Criterion};
use machine::Machine;
use peers::Peers;
use report::Round;

const USAGE: &str = "\
cargo xtask bench [--quick] [--rounds N] [--filter TEXT] [--no-peers] [--native] [--out DIR]

    --quick        one round, short criterion times (≈ 1 min; for a look, not for docs)
    --rounds N     peer/armctl alternations (default 3; the report gives medians over rounds)
    --filter TEXT  only benchmarks whose id contains TEXT (e.g. `ur5/`, `rls`)
    --no-peers     armctl only, even if the peers are installed
    --native       build the benchmarks with -C target-cpu=native (the Pinocchio
                   harness is -march=native: like for like) in target/bench-native;
                   reported as such, in target/bench/native unless --out is given
    --out DIR      report directory (default target/bench)

Peers: the virtualenv at $ARMCTL_PEERS (default ~/.cache/armctl-peers),
installed by `bash xtask/peers/setup.sh`; never required. Exit status: 0
done, 1 a benchmark or peer failed, 2 usage, set-up error or a debug build.";

/// Options of `cargo xtask bench`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Options {
    pub quick: bool,
    pub rounds: usize,
    pub filter: Option<String>,
    pub peers: bool,
    pub native: bool,
    pub out: PathBuf,
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut o = Options {
        quick: false,
        rounds: 3,
        filter: None,
        peers: true,
        native: false,
        out: PathBuf::from("target/bench"),
    };
    let mut rounds_given = false;
    let mut out_given = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => o.quick = true,
            "--no-peers" => o.peers = false,
            "--native" => o.native = true,
            "--rounds" => {
                let n = it.next().ok_or("--rounds needs a number")?;
                o.rounds = n
                    .parse()
                    .map_err(|_| format!("--rounds: `{n}` is not a number"))?;
                if o.rounds == 0 {
                    return Err("--rounds must be at least 1".into());
                }
                rounds_given = true;
            }
            "--filter" => o.filter = Some(it.next().ok_or("--filter needs a text")?.clone()),
            "--out" => {
                o.out = PathBuf::from(it.next().ok_or("--out needs a directory")?);
                out_given = true;
            }
            "-h" | "--help" => return Err(String::new()),
            other => return Err(format!("unknown option `{other}`")),
        }
    }
    if o.quick && !rounds_given {
        o.rounds = 1;
    }
    // The native build reports beside the generic one, not over it.
    if o.native && !out_given {
        o.out = PathBuf::from("target/bench/native");
    }
    Ok(o)
}

/// Entry point: `args` are the arguments after `bench`.
pub(crate) fn main(args: &[String]) -> ExitCode {
    let opts = match parse(args) {
        Ok(o) => o,
        Err(msg) if msg.is_empty() => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(msg) => {
            eprintln!("xtask bench: error: {msg}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&opts) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("xtask bench: error: {e}");
            ExitCode::from(2)
        }
    }
}

/// The peer run that precedes a unit of armctl benchmarks.
#[derive(Debug, Clone, PartialEq)]
enum PeerRun {
    Pinocchio(&'static str),
    Mujoco(Vec<&'static str>),
}

/// Splits one binary's benchmarks into the units run back to back with a
/// peer: `ROBOT/…` after Pinocchio on ROBOT, the rest after MuJoCo on the
/// robots of its closed-loop/plant-step benchmarks (if any).
fn units(ids: &[String]) -> Vec<(Option<PeerRun>, Vec<String>)> {
    let mut rest: Vec<String> = ids.to_vec();
    let mut out = Vec::new();
    for robot in peers::PINOCCHIO_ROBOTS {
        let prefix = format!("{robot}/");
        let unit: Vec<String> = rest
            .iter()
            .filter(|id| id.starts_with(&prefix))
            .cloned()
            .collect();
        if !unit.is_empty() {
            rest.retain(|id| !id.starts_with(&prefix));
            out.push((Some(PeerRun::Pinocchio(robot)), unit));
        }
    }
    if !rest.is_empty() {
        let mujoco: Vec<&'static str> = peers::MUJOCO_ROBOTS
            .into_iter()
            .filter(|robot| {
                rest.iter().any(|id| {
                    *id == format!("closed_loop_1s/{robot}") || *id == format!("plant_rk4_100_steps/{robot}")
                })
            })
            .collect();
        out.push(((!mujoco.is_empty()).then_some(PeerRun::Mujoco(mujoco)), rest));
    }
    out
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// Runs everything; `Ok(false)` if some benchmark or peer failed (the report
/// is still written, with the failures listed).
fn run(opts: &Options) -> Result<bool, String> {
    let root = workspace_root();
    let out = if opts.out.is_absolute() {
        opts.out.clone()
    } else {
        root.join(&opts.out)
    };
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let started = Instant::now();
    let mut machine = Machine::probe(&root, opts);
    eprintln!(
        "xtask bench: {} ({} cores), load average {}, {}",
        machine.cpu, machine.cores, machine.load_start, machine.rustc
    );
    let binaries = cargo_bench::build(&root, opts)?;
    let criterion = Criterion::new(&out.join("criterion"), opts.quick);
    let benches: Vec<(BenchBinary, Vec<String>)> = binaries
        .into_iter()
        .map(|b| {
            let ids = criterion.list(&b, opts.filter.as_deref())?;
            Ok((b, ids))
        })
        .collect::<Result<_, String>>()?;
    let total: usize = benches.iter().map(|(_, ids)| ids.len()).sum();
    eprintln!(
        "xtask bench: {total} benchmarks in {} binaries: {}",
        benches.len(),
        benches
            .iter()
            .map(|(b, ids)| format!("{}/{} ({})", b.package, b.name, ids.len()))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let peers = if opts.peers {
        Peers::detect(&root, &out.join("peers"), opts.quick)
    } else {
        Peers::disabled()
    };
    eprintln!("xtask bench: peers: {}", peers.describe());
    // The load that matters is the one the measurements see, not the
    // build's (benchmarks, Pinocchio harness) own.
    machine.measure_started();
    if machine.loaded() {
        eprintln!(
            "xtask bench: warning: CPU {:.0} % busy with other work (load average {} on {} cores) — numbers taken now are unreliable; run on a quiet machine",
            100.0 * machine.busy_start.unwrap_or(f64::NAN),
            machine.load_start,
            machine.cores
        );
    }
    // Warm-up: one short pass over everything, discarded (CPU clocks,
    // caches, page faults of freshly built binaries).
    if !opts.quick {
        eprintln!("xtask bench: warm-up pass (discarded)");
        let warm = Criterion::warm_up(&out.join("criterion-warmup"));
        for (b, ids) in &benches {
            if !ids.is_empty() {
                let _ = warm.run(b, ids);
            }
        }
        let _ = peers.pinocchio("ur5");
    }
    let mut rounds = Vec::with_capacity(opts.rounds);
    let mut failures = Vec::new();
    for r in 1..=opts.rounds {
        eprintln!("xtask bench: round {r}/{}", opts.rounds);
        let mut round = Round::default();
        for (b, ids) in &benches {
            for (peer, unit) in units(ids) {
                match peer {
                    Some(PeerRun::Pinocchio(robot)) => match peers.pinocchio(robot) {
                        Ok(Some(p)) => {
                            round.pinocchio.insert(robot.to_string(), p);
                        }
                        Ok(None) => {}
                        Err(e) => failures.push(format!("round {r}: Pinocchio {robot}: {e}")),
                    },
                    Some(PeerRun::Mujoco(robots)) => {
                        for robot in robots {
                            match peers.mujoco(robot) {
                                Ok(Some(p)) => {
                                    round.mujoco.insert(robot.to_string(), p);
                                }
                                Ok(None) => {}
                                Err(e) => failures.push(format!("round {r}: MuJoCo {robot}: {e}")),
                            }
                        }
                    }
                    None => {}
                }
                match criterion.run(b, &unit) {
                    Ok(medians) => round.armctl.extend(medians),
                    Err(e) => failures.push(format!("round {r}: {}/{}: {e}", b.package, b.name)),
                }
            }
        }
        rounds.push(round);
    }
    machine.finish(started.elapsed().as_secs_f64());
    let summary = report::summarise(&machine, &peers, &benches, &rounds, &failures);
    report::write(&out, &summary)?;
    report::print(&summary);
    eprintln!(
        "xtask bench: {:.0} s; report: {}",
        started.elapsed().as_secs_f64(),
        out.join("REPORT.md").display()
    );
    for f in &failures {
        eprintln!("xtask bench: failed: {f}");
    }
    Ok(failures.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn options_parse_and_reject() {
        let o = parse(&args("")).unwrap();
        assert_eq!((o.rounds, o.quick, o.peers, o.native), (3, false, true, false));
        let o = parse(&args("--quick --filter ur5/ --no-peers --out /tmp/x")).unwrap();
        assert_eq!((o.rounds, o.filter.as_deref(), o.peers), (1, Some("ur5/"), false));
        assert_eq!(o.out, PathBuf::from("/tmp/x"));
        assert_eq!(parse(&args("--quick --rounds 2")).unwrap().rounds, 2);
        assert!(parse(&args("--rounds 0")).is_err());
        assert!(parse(&args("--rounds x")).is_err());
        assert!(parse(&args("--frobnicate")).is_err());
        assert_eq!(parse(&args("--help")), Err(String::new()));
        // --native reports beside the generic run unless told otherwise.
        assert_eq!(
            parse(&args("--native")).unwrap().out,
            PathBuf::from("target/bench/native")
        );
        assert_eq!(parse(&args("--native --out o")).unwrap().out, PathBuf::from("o"));
    }

    #[test]
    fn benchmarks_are_grouped_behind_their_peer() {
        let ids: Vec<String> = [
            "ur5/rnea",
            "panda/aba",
            "ur5/fk",
            "closed_loop_1s/ur5",
            "plant_rk4_100_steps/puma560",
            "x/y",
        ]
        .map(String::from)
        .to_vec();
        let u = units(&ids);
        assert_eq!(
            u[0],
            (
                Some(PeerRun::Pinocchio("ur5")),
                vec!["ur5/rnea".into(), "ur5/fk".into()]
            )
        );
        assert_eq!(
            u[1],
            (Some(PeerRun::Pinocchio("panda")), vec!["panda/aba".into()])
        );
        assert_eq!(u[2].0, Some(PeerRun::Mujoco(vec!["ur5", "puma560"])));
        assert_eq!(u[2].1.len(), 3);
        assert_eq!(units(&["a/b".to_string()]), vec![(None, vec!["a/b".to_string()])]);
    }
}
