//! The conventional command-line interface, run as a process: `--help` on
//! every subcommand, `--version`, suggestions for typos, `--opt=value`, `-`
//! for standard input and output, `--quiet`, completions, the documented exit
//! statuses (`docs/cli.md`) and no panic on a closed pipe.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn armctl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_armctl"))
        .args(args)
        .output()
        .expect("run armctl")
}

/// Runs with `input` on standard input.
fn armctl_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_armctl"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn armctl");
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armctl-cli-interface-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SUBCOMMANDS: &[&str] = &["inspect", "dynamics", "run", "sweep", "completions"];

#[test]
fn version_prints_the_crate_version() {
    let o = armctl(&["--version"]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(stdout(&o).trim(), format!("armctl {}", env!("CARGO_PKG_VERSION")));
    // propagated to the subcommands
    let o = armctl(&["run", "--version"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn every_subcommand_has_help_both_ways() {
    for sub in SUBCOMMANDS {
        let a = armctl(&[sub, "--help"]);
        assert_eq!(a.status.code(), Some(0), "{sub} --help: {}", stderr(&a));
        let text = stdout(&a);
        assert!(text.contains(&format!("Usage: armctl {sub}")), "{sub}: {text}");
        let b = armctl(&["help", sub]);
        assert_eq!(b.status.code(), Some(0), "help {sub}");
        assert_eq!(stdout(&b), text, "`armctl help {sub}` is `armctl {sub} --help`");
    }
    let o = armctl(&["run", "-h"]);
    assert!(stdout(&o).contains("--out <DIR>") && stdout(&o).contains("--set <KEY=VALUE>"));
    let o = armctl(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    for sub in SUBCOMMANDS {
        assert!(stdout(&o).contains(sub), "{sub} listed");
    }
}

#[test]
fn typos_get_a_suggestion_and_exit_2() {
    for (typed, meant) in [("rnu", "run"), ("inspct", "inspect"), ("sweeep", "sweep")] {
        let o = armctl(&[typed]);
        assert_eq!(o.status.code(), Some(2), "{typed}");
        let err = stderr(&o);
        assert!(
            err.contains(&format!("unrecognized subcommand '{typed}'"))
                && err.contains("similar subcommand")
                && err.contains(&format!("'{meant}'")),
            "{typed}: {err}"
        );
    }
    let o = armctl(&["inspect", "--modle", "puma560"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("a similar argument exists: '--model'"),
        "{}",
        stderr(&o)
    );
    // no subcommand: usage on stderr, status 2
    let o = armctl(&[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("Usage: armctl"));
}

#[test]
fn equals_form_and_short_options() {
    let a = armctl(&["inspect", "--model=puma560"]);
    let b = armctl(&["inspect", "-m", "puma560"]);
    let c = armctl(&["inspect", "--model", "puma560"]);
    assert_eq!(a.status.code(), Some(0), "{}", stderr(&a));
    assert_eq!(stdout(&a), stdout(&c));
    assert_eq!(stdout(&b), stdout(&c));
    assert!(stdout(&a).starts_with("model: puma560\n"));
}

#[test]
fn model_from_stdin_equals_model_from_file() {
    let path = repo("crates/armctl-dynamics/urdf/ur5.urdf");
    let text = std::fs::read(&path).unwrap();
    let from_file = armctl(&["inspect", "--model", path.to_str().unwrap()]);
    let from_stdin = armctl_stdin(&["inspect", "--model", "-"], &text);
    assert_eq!(from_stdin.status.code(), Some(0), "{}", stderr(&from_stdin));
    assert_eq!(stdout(&from_stdin), stdout(&from_file));
    // a broken document on stdin is invalid input named `<stdin>`
    let o = armctl_stdin(&["inspect", "--model", "-"], b"<robot name=\"x\"><link");
    assert_eq!(o.status.code(), Some(3));
    assert!(
        stderr(&o).starts_with("armctl: error: <stdin>:"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn states_from_stdin_and_output_to_a_file() {
    let states = "{\"q\": [0.1, 0.2]}\n{\"q\": [0.3, -0.4], \"qd\": [1, 2]}\n";
    let piped = armctl_stdin(
        &["dynamics", "--model", "planar_2r", "--states", "-"],
        states.as_bytes(),
    );
    assert_eq!(piped.status.code(), Some(0), "{}", stderr(&piped));
    let lines: Vec<&str> = std::str::from_utf8(&piped.stdout).unwrap().lines().collect();
    assert_eq!(lines.len(), 3, "header + 2 states");
    assert!(lines[0].contains("joint_names"));

    let d = tmp("dyn-out");
    let out = d.join("result.jsonl");
    let o = armctl_stdin(
        &[
            "dynamics",
            "--model",
            "planar_2r",
            "--states=-",
            "--output",
            out.to_str().unwrap(),
        ],
        states.as_bytes(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "nothing on stdout with --output FILE");
    assert_eq!(std::fs::read(&out).unwrap(), piped.stdout);
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "no temporary file left: {leftovers:?}");

    // a bad line: error on stderr, and no file under the final name
    let bad = d.join("bad.jsonl");
    let o = armctl_stdin(
        &[
            "dynamics",
            "--model",
            "planar_2r",
            "--states",
            "-",
            "-o",
            bad.to_str().unwrap(),
        ],
        b"{\"q\": [0, 0]}\n{\"q\": [0]}\n",
    );
    assert_eq!(o.status.code(), Some(3));
    assert!(stderr(&o).contains("<stdin>:2:"), "{}", stderr(&o));
    assert!(!bad.exists(), "a failed run leaves no file that looks complete");
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1, "temporary removed");

    // both from stdin: usage error
    let o = armctl_stdin(&["dynamics", "--model", "-", "--states", "-"], b"");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("both read standard input"));
    // an output directory that does not exist: I/O error
    let o = armctl_stdin(
        &[
            "dynamics",
            "--model",
            "planar_2r",
            "--states",
            "-",
            "-o",
            "/no/such/dir/x.jsonl",
        ],
        states.as_bytes(),
    );
    assert_eq!(o.status.code(), Some(5), "{}", stderr(&o));
    assert!(stderr(&o).contains("/no/such/dir/x.jsonl"));
}

/// Reads one line of the output, closes the pipe and checks that armctl
/// stops quietly with status 0.
fn closed_pipe_is_quiet(args: &[&str], stdin: Option<&[u8]>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_armctl"))
        .args(args)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    if let Some(input) = stdin {
        let mut pipe = child.stdin.take().unwrap();
        let input = input.to_vec();
        // write from a thread: armctl reads all input before writing
        std::thread::spawn(move || {
            let _ = pipe.write_all(&input);
        });
    }
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(!first.is_empty());
    // the reader is dropped here: the pipe is closed, like `| head -1`
    let out = child.wait_with_output().unwrap();
    let err = stderr(&out);
    assert!(!err.contains("panicked") && !err.contains("Broken pipe"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
}

#[test]
fn closed_stdout_ends_quietly() {
    closed_pipe_is_quiet(&["inspect", "--model", "puma560"], None);
    closed_pipe_is_quiet(&["help"], None);
    closed_pipe_is_quiet(&["completions", "zsh"], None);
    // far more output than a pipe buffers (64 KiB), so the write must fail
    let states = "{\"q\": [0.1, 0.2], \"qd\": [0.3, 0.4]}\n".repeat(5000);
    closed_pipe_is_quiet(
        &["dynamics", "--model", "planar_2r", "--states", "-"],
        Some(states.as_bytes()),
    );
}

#[test]
fn completions_for_every_shell() {
    for (shell, marker) in [
        ("bash", "complete -F"),
        ("zsh", "#compdef armctl"),
        ("fish", "complete -c armctl"),
        ("elvish", "edit:completion:arg-completer[armctl]"),
        ("powershell", "Register-ArgumentCompleter"),
    ] {
        let o = armctl(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{shell}");
        let text = stdout(&o);
        assert!(text.contains(marker), "{shell}: {text:.200}");
        assert!(text.contains("inspect") && text.contains("model"), "{shell}");
    }
    let o = armctl(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("possible values"), "{}", stderr(&o));
}

#[test]
fn quiet_run_prints_nothing_and_redirected_stderr_gets_no_progress_bar() {
    let scenario = repo("examples/puma560_pd_gravity.toml");
    let d = tmp("quiet");
    // 2,000 samples: long enough for a progress bar, were stderr a terminal
    let o = armctl(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        d.join("a").to_str().unwrap(),
        "--no-plots",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("wrote"), "result line: {}", stdout(&o));
    assert!(
        !stderr(&o).contains('\r'),
        "no progress bar into a pipe: {:?}",
        stderr(&o)
    );
    let o = armctl(&[
        "--quiet",
        "run",
        scenario.to_str().unwrap(),
        "--out",
        d.join("b").to_str().unwrap(),
        "--no-plots",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "{}", stdout(&o));
    // `-q` is global: accepted after the subcommand too
    let o = armctl(&[
        "run",
        scenario.to_str().unwrap(),
        "-q",
        "--out",
        d.join("c").to_str().unwrap(),
        "--no-plots",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(o.stdout.is_empty());
    assert_eq!(
        std::fs::read(d.join("b/log.csv")).unwrap(),
        std::fs::read(d.join("a/log.csv")).unwrap()
    );
}

#[test]
fn unreadable_scenario_is_an_io_error() {
    let d = tmp("unreadable");
    let o = armctl(&["run", "/no/such/scenario.toml", "--out", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(5), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("/no/such/scenario.toml: cannot read"),
        "{}",
        stderr(&o)
    );
    let o = armctl(&["sweep", "/no/such/sweep.toml", "--out", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(5));
    // missing required arguments: usage
    let o = armctl(&["sweep", "--out", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("<FILE>"), "{}", stderr(&o));
}

/// An installed binary has no source tree beside it: every built-in robot,
/// in `inspect` and in a scenario, must come from the binary itself.
#[test]
fn built_in_robots_work_from_a_copied_binary() {
    let d = tmp("installed");
    let bin = d.join("armctl");
    std::fs::copy(env!("CARGO_BIN_EXE_armctl"), &bin).unwrap();
    // Another test thread forking while the copy was open for writing holds
    // the file open in its child for an instant: exec then fails with
    // ETXTBSY ("text file busy"), which is the test's race, not armctl's.
    let run = |args: &[&str]| {
        for _ in 0..50 {
            match Command::new(&bin).args(args).current_dir(&d).output() {
                Err(e) if e.kind() == std::io::ErrorKind::ExecutableFileBusy => {
                    std::thread::sleep(std::time::Duration::from_millis(100))
                }
                r => return r.unwrap(),
            }
        }
        panic!("{}: still busy after 5 s", bin.display())
    };
    for robot in ["ur5", "panda", "puma560", "stanford", "li_han_3dof", "planar_2r"] {
        let o = run(&["inspect", "--model", robot]);
        assert_eq!(o.status.code(), Some(0), "{robot}: {}", stderr(&o));
        assert!(stdout(&o).starts_with("model: "), "{robot}");
    }
    let o = run(&["inspect", "--model", "ur5"]);
    assert!(stdout(&o).contains("shoulder_pan_joint"));
    // a scenario naming `ur5`, run from the temporary directory
    let text = std::fs::read_to_string(repo("examples/ur5_computed_torque.toml")).unwrap();
    assert!(text.contains("\"ur5\""), "the example uses the built-in ur5");
    std::fs::write(d.join("ur5.toml"), text).unwrap();
    let o = run(&["-q", "run", "ur5.toml", "--out", "out", "--no-plots"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(d.join("out/log.csv").is_file());
}

#[test]
fn out_is_validated_before_any_work() {
    let d = tmp("outcheck");
    // An invalid scenario: had it been read first, the error would be about it (status 3).
    let broken = d.join("broken.toml");
    std::fs::write(&broken, "[robot\nmodel = ").unwrap();
    let s = broken.to_str().unwrap();
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    for (out, code, needle) in [
        ("", 2, "a value is required for '--out <DIR>'"),
        ("/", 2, "filesystem root"),
        ("-", 2, "not a directory"),
        (file.to_str().unwrap(), 5, "not a directory"),
        ("/proc/armctl-x", 5, "/proc/armctl-x"),
    ] {
        let o = armctl(&["run", s, "--out", out, "--no-plots"]);
        assert_eq!(o.status.code(), Some(code), "--out {out:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "--out {out:?}: {}", stderr(&o));
        let o = armctl(&["sweep", s, "--out", out]);
        assert_eq!(o.status.code(), Some(code), "sweep --out {out:?}: {}", stderr(&o));
    }
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        "x",
        "the file is untouched"
    );
}

#[test]
fn reusing_an_output_directory_needs_force_which_clears_only_armctl_files() {
    let scenario = repo("examples/ur5_computed_torque.toml");
    let s = scenario.to_str().unwrap();
    let d = tmp("force");
    let out = d.join("out");
    let o = armctl(&["-q", "run", s, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.join("joints.png").is_file() && out.join("log.csv").is_file());
    let names = |dir: &Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert!(
        names(&out).iter().all(|n| !n.contains("partial")),
        "no temporary files left: {:?}",
        names(&out)
    );
    std::fs::write(out.join("my-notes.txt"), "keep me").unwrap();
    // again without --force: refused, nothing changed
    let before = names(&out);
    let o = armctl(&["-q", "run", s, "--out", out.to_str().unwrap(), "--no-plots"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(names(&out), before);
    // with --force and without figures: the old figures go, the notes stay
    let o = armctl(&[
        "-q",
        "run",
        s,
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!out.join("joints.png").exists(), "previous run's figures removed");
    assert!(out.join("log.csv").is_file() && out.join("summary.json").is_file());
    assert_eq!(
        std::fs::read_to_string(out.join("my-notes.txt")).unwrap(),
        "keep me"
    );
    // an existing empty directory is fine
    let empty = d.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = armctl(&["-q", "run", s, "--out", empty.to_str().unwrap(), "--no-plots"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn a_million_second_scenario_is_refused_up_front_not_aborted() {
    let scenario = repo("examples/ur5_computed_torque.toml");
    let d = tmp("huge");
    let o = armctl(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
        "--set",
        "sim.duration_s=1e6",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        !err.contains("memory allocation") && !err.contains("panicked"),
        "{err}"
    );
    assert!(
        err.contains("GiB") && err.contains("--max-log-mib") && err.contains("sim.duration_s"),
        "{err}"
    );
    assert!(!d.join("out/log.csv").exists());
    // the limit is a choice: a short run passes under a small limit, fails under a tiny one
    let o = armctl(&[
        "-q",
        "run",
        scenario.to_str().unwrap(),
        "--out",
        d.join("small").to_str().unwrap(),
        "--no-plots",
        "--max-log-mib=0",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
}

/// Joints are numbered from 0 in the figures as in the CSV columns and the
/// warnings; Li–Han's ΔX is drawn as the controller state it is, not as
/// "estimated parameters".
#[test]
fn figures_number_joints_from_zero_and_name_li_han_state() {
    let scenario = repo("examples/li_han_3dof_curve.toml");
    let d = tmp("figures");
    let out = d.join("out");
    let o = armctl(&[
        "-q",
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--set",
        "sim.duration_s=0.3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("log.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.contains("q_0,q_1,q_2,") && !header.contains("q_3"),
        "{header}"
    );
    let joints = std::fs::read_to_string(out.join("joints.svg")).unwrap();
    for i in 0..3 {
        assert!(
            joints.contains(&format!("joint {i} `")),
            "joint {i} in the figure"
        );
    }
    assert!(!joints.contains("joint 3 `"), "no joint 3 on a 3-joint arm");
    let state = std::fs::read_to_string(out.join("controller_state.svg")).unwrap();
    assert!(
        state.contains("controller state ΔX"),
        "titled as a controller state"
    );
    assert!(!state.contains("estimated parameters"));
    assert!(!out.join("parameters.svg").exists());
}

/// Fields of a CSV line (quoted fields may hold commas).
fn split_csv(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(String::new()),
            c => out.last_mut().unwrap().push(c),
        }
    }
    out
}

/// A small sweep over the UR5 example: 2 × 2 grid plus a derived seed.
fn ur5_sweep(d: &Path) -> PathBuf {
    let base = repo("examples/ur5_computed_torque.toml");
    std::fs::copy(&base, d.join("ur5.toml")).unwrap();
    let f = d.join("grid.toml");
    std::fs::write(
        &f,
        "base = \"ur5.toml\"\n[grid]\n\"controller.period_s\" = [0.008, 0.016]\n\"sim.duration_s\" = [0.4, 0.6]\n",
    )
    .unwrap();
    f
}

#[test]
fn sweep_table_is_tidy_and_sharded_merge_equals_unsharded() {
    let d = tmp("shards");
    let grid = ur5_sweep(&d);
    let g = grid.to_str().unwrap();
    let all = d.join("all");
    let o = armctl(&[
        "-q",
        "sweep",
        g,
        "--out",
        all.to_str().unwrap(),
        "--seed",
        "5",
        "--jobs",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = std::fs::read_to_string(all.join("summary.csv")).unwrap();
    let mut lines = table.lines();
    let header = split_csv(lines.next().unwrap());
    for col in [
        "index",
        "name",
        "controller.period_s",
        "sim.duration_s",
        "seed",
        "status",
        "error",
        "rms_hand_error_m",
        "max_error_per_joint[0]",
        "max_error_per_joint[5]",
        "rms_error_second_half_per_joint[5]",
    ] {
        assert!(header.iter().any(|h| h == col), "column {col} in {header:?}");
    }
    assert!(
        !header.iter().any(|h| h == "max_error_per_joint[6]"),
        "UR5 has 6 joints"
    );
    let rows: Vec<Vec<String>> = lines.map(split_csv).collect();
    assert_eq!(rows.len(), 4);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len(), "row {k}");
        assert_eq!(r[col("index")], k.to_string(), "sorted by grid index");
        assert_eq!(r[col("status")], "ok");
        assert!(r[col("max_error_per_joint[3]")].parse::<f64>().is_ok());
    }
    let periods: Vec<&str> = rows
        .iter()
        .map(|r| r[col("controller.period_s")].as_str())
        .collect();
    assert!(
        periods.contains(&"0.008") && periods.contains(&"0.016"),
        "{periods:?}"
    );
    let seeds: Vec<&str> = rows.iter().map(|r| r[col("seed")].as_str()).collect();
    assert!(
        seeds.windows(2).all(|w| w[0] != w[1]),
        "a seed per run: {seeds:?}"
    );

    // three shards, merged: the same bytes
    let mut shard_dirs = Vec::new();
    for i in 1..=3 {
        let sd = d.join(format!("shard{i}"));
        let o = armctl(&[
            "-q",
            "sweep",
            g,
            "--out",
            sd.to_str().unwrap(),
            "--seed=5",
            "--shard",
            &format!("{i}/3"),
        ]);
        assert_eq!(o.status.code(), Some(0), "shard {i}: {}", stderr(&o));
        shard_dirs.push(sd);
    }
    let one = std::fs::read_to_string(shard_dirs[0].join("summary.csv")).unwrap();
    assert_eq!(one.lines().count(), 1 + 2, "shard 1/3 of 4 runs: runs 0 and 3");
    let merged = d.join("merged");
    let mut args = vec!["sweep-merge"];
    args.extend(shard_dirs.iter().map(|p| p.to_str().unwrap()));
    args.extend(["--out", merged.to_str().unwrap()]);
    let o = armctl(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(merged.join("summary.csv")).unwrap(),
        table,
        "bit for bit"
    );
    // merging a shard twice is refused
    let o = armctl(&[
        "sweep-merge",
        shard_dirs[0].to_str().unwrap(),
        shard_dirs[0].to_str().unwrap(),
        "--out",
        d.join("twice").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3));
    assert!(stderr(&o).contains("two shards"), "{}", stderr(&o));
    let o = armctl(&[
        "sweep",
        g,
        "--out",
        d.join("x").to_str().unwrap(),
        "--shard",
        "4/3",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn interrupted_sweep_resumes_where_it_stopped() {
    let d = tmp("resume");
    let grid = ur5_sweep(&d);
    let g = grid.to_str().unwrap();
    let out = d.join("out");
    let o = armctl(&["-q", "sweep", g, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let full = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    // as if stopped after two runs, in the middle of writing a third row
    let kept: Vec<&str> = full.lines().take(3).collect();
    std::fs::write(out.join("summary.csv"), kept.join("\n") + "\n2,ur5_comp").unwrap();
    let o = armctl(&["sweep", g, "--out", out.to_str().unwrap(), "--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("2 runs (2 skipped as already done)"),
        "{}",
        stdout(&o)
    );
    assert_eq!(std::fs::read_to_string(out.join("summary.csv")).unwrap(), full);
    // --set changes the columns: resuming into that table is refused
    let o = armctl(&[
        "sweep",
        g,
        "--out",
        out.to_str().unwrap(),
        "--resume",
        "--set",
        "seed=3",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn failed_sweep_runs_are_reported_with_their_reason() {
    let d = tmp("sweepfail");
    let base = repo("examples/ur5_computed_torque.toml");
    std::fs::copy(&base, d.join("ur5.toml")).unwrap();
    let f = d.join("bad.toml");
    std::fs::write(
        &f,
        "base = \"ur5.toml\"\n[grid]\n\"controller.period_s\" = [0.016, -1.0]\n",
    )
    .unwrap();
    let o = armctl(&[
        "-q",
        "sweep",
        f.to_str().unwrap(),
        "--out",
        d.join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("armctl: warning: run 1 ") && err.contains("period_s"),
        "{err}"
    );
    let table = std::fs::read_to_string(d.join("o/summary.csv")).unwrap();
    assert!(table.lines().nth(2).unwrap().contains(",invalid,"), "{table}");
}

#[test]
fn plot_draws_log_columns_and_sweep_metrics() {
    let d = tmp("plot");
    let grid = ur5_sweep(&d);
    let sw = d.join("sw");
    let o = armctl(&[
        "-q",
        "sweep",
        grid.to_str().unwrap(),
        "--out",
        sw.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = sw.join("summary.csv");
    let fig = d.join("period.svg");
    let o = armctl(&[
        "plot",
        table.to_str().unwrap(),
        "--x",
        "controller.period_s",
        "--y",
        "rms_hand_error_m",
        "--by",
        "sim.duration_s",
        "--out",
        fig.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&fig).unwrap();
    // one line per value of the second parameter, named in the legend
    assert!(
        svg.contains("sim.duration_s = 0.4") && svg.contains("sim.duration_s = 0.6"),
        "legend"
    );

    let run = d.join("run");
    let scenario = repo("examples/ur5_computed_torque.toml");
    let o = armctl(&[
        "-q",
        "run",
        scenario.to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
        "--no-plots",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let png = d.join("joint0.png");
    let log = run.join("log.csv");
    let o = armctl(&[
        "plot",
        log.to_str().unwrap(),
        "--y",
        "q_0,qref_0",
        "--y",
        "u_0",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    // unknown column: invalid input, naming the columns there are
    let o = armctl(&[
        "plot",
        log.to_str().unwrap(),
        "--y",
        "q_9",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3));
    assert!(
        stderr(&o).contains("no column `q_9`") && stderr(&o).contains("qref_0"),
        "{}",
        stderr(&o)
    );
    let o = armctl(&["plot", log.to_str().unwrap(), "--y", "q_0", "--out", "fig.pdf"]);
    assert_eq!(o.status.code(), Some(2));
}
