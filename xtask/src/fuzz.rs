//! `cargo xtask fuzz [--seconds N] [--target T]... [--update-corpus]`:
//! coverage-guided fuzzing of armctl's parsers with AFL++ through afl.rs
//! (`cargo afl`, stable toolchain). Builds the targets of `crates/armctl-fuzz`
//! instrumented, runs each for N seconds at the lowest CPU priority (`nice
//! -n 19`: campaigns take only idle CPU), prints the executions and coverage
//! AFL++ reports, and copies every crash or hang into
//! `crates/armctl-fuzz/regressions/TARGET/`, where the ordinary `cargo test`
//! replays it. `--update-corpus` replaces the committed corpus by the
//! minimised queue (`afl-cmin`), keeping the hand-written `seed-*` files.
//! `docs/fuzzing.md` explains the set-up and records the campaigns.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};

const USAGE: &str = "\
cargo xtask fuzz [--seconds N] [--target T]... [--update-corpus]

    --seconds N       run each target for N seconds (default 60)
    --target T        only this target (repeatable; default: all of urdf, states)
    --update-corpus   replace crates/armctl-fuzz/corpus/T by the minimised queue

Needs cargo-afl (`cargo install cargo-afl`). Exit status: 0 no crash, 1 new
crashes or hangs saved to crates/armctl-fuzz/regressions/, 2 usage or set-up error.";

const TARGETS: &[&str] = &["urdf", "states"];

/// Options of `cargo xtask fuzz`.
#[derive(Debug, Clone, PartialEq)]
struct Options {
    seconds: u64,
    targets: Vec<String>,
    update_corpus: bool,
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut o = Options {
        seconds: 60,
        targets: Vec::new(),
        update_corpus: false,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let (flag, inline) = match a.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f, Some(v.to_string())),
            _ => (a.as_str(), None),
        };
        let mut value = |name: &str| {
            inline
                .clone()
                .or_else(|| it.next().cloned())
                .ok_or(format!("{name} needs a value"))
        };
        match flag {
            "--seconds" => {
                let v = value("--seconds")?;
                o.seconds = v
                    .parse()
                    .map_err(|_| format!("--seconds: `{v}` is not a whole number"))?;
                if o.seconds == 0 {
                    return Err("--seconds must be at least 1".into());
                }
            }
            "--target" => {
                let t = value("--target")?;
                if !TARGETS.contains(&t.as_str()) {
                    return Err(format!("unknown target `{t}` (targets: {})", TARGETS.join(", ")));
                }
                o.targets.push(t);
            }
            "--update-corpus" => o.update_corpus = true,
            "-h" | "--help" => return Err(String::new()),
            other => return Err(format!("unknown option `{other}`")),
        }
    }
    if o.targets.is_empty() {
        o.targets = TARGETS.iter().map(|s| s.to_string()).collect();
    }
    Ok(o)
}

/// Runs `cargo xtask fuzz ARGS`.
pub fn main(args: &[String]) -> ExitCode {
    let opts = match parse(args) {
        Ok(o) => o,
        Err(msg) if msg.is_empty() => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(msg) => {
            eprintln!("xtask fuzz: error: {msg}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match fuzz(&opts) {
        Ok(0) => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(msg) => {
            eprintln!("xtask fuzz: error: {msg}");
            ExitCode::from(2)
        }
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace root")
        .to_path_buf()
}

/// A command at the lowest CPU priority when `nice` exists.
fn niced(program: &str) -> Command {
    let has_nice = Command::new("nice")
        .arg("true")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if has_nice {
        let mut c = Command::new("nice");
        c.args(["-n", "19", program]);
        c
    } else {
        Command::new(program)
    }
}

/// Runs every requested target; the number of new crash and hang files.
fn fuzz(o: &Options) -> Result<usize, String> {
    let root = root();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let afl = Command::new(&cargo)
        .args(["afl", "--version"])
        .output()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !afl.status.success() {
        return Err("cargo-afl is not installed: run `cargo install cargo-afl` (docs/fuzzing.md)".into());
    }
    let target_dir = root.join("target/fuzz");
    eprintln!("xtask fuzz: building the targets with AFL++ instrumentation (target/fuzz)");
    let status = niced(&cargo)
        .args([
            "afl",
            "build",
            "--release",
            "-p",
            "armctl-fuzz",
            "--features",
            "afl",
            "--bins",
        ])
        .current_dir(&root)
        .env("CARGO_TARGET_DIR", &target_dir)
        .status()
        .map_err(|e| format!("cargo afl build: {e}"))?;
    if !status.success() {
        return Err(format!("cargo afl build failed ({status})"));
    }
    let mut new_files = 0;
    for t in &o.targets {
        new_files += fuzz_one(&root, &cargo, &target_dir, t, o)?;
    }
    Ok(new_files)
}

fn fuzz_one(root: &Path, cargo: &str, target_dir: &Path, t: &str, o: &Options) -> Result<usize, String> {
    let crate_dir = root.join("crates/armctl-fuzz");
    let corpus = crate_dir.join("corpus").join(t);
    let dict = crate_dir.join("dict").join(format!("{t}.dict"));
    let bin = target_dir.join("release").join(format!("fuzz_{t}"));
    let out = target_dir.join("out").join(t);
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let log_path = target_dir.join("out").join(format!("{t}.log"));
    let log = std::fs::File::create(&log_path).map_err(|e| format!("{}: {e}", log_path.display()))?;
    eprintln!(
        "xtask fuzz: {t}: {} s under nice -n 19 (AFL++ output in {})",
        o.seconds,
        log_path.display()
    );
    let status = niced(cargo)
        .args(["afl", "fuzz", "-i"])
        .arg(&corpus)
        .arg("-o")
        .arg(&out)
        .arg("-x")
        .arg(&dict)
        .args(["-V", &o.seconds.to_string(), "--"])
        .arg(&bin)
        .current_dir(root)
        // No curses screen; resume an earlier campaign in the same output
        // directory; no CPU pinning (the machine is shared); the checks on
        // core dumps and CPU frequency scaling need root settings we do not
        // change.
        .env("AFL_NO_UI", "1")
        .env("AFL_AUTORESUME", "1")
        .env("AFL_NO_AFFINITY", "1")
        .env("AFL_SKIP_CPUFREQ", "1")
        .env("AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES", "1")
        .stdout(log.try_clone().map_err(|e| e.to_string())?)
        .stderr(log)
        .status()
        .map_err(|e| format!("cargo afl fuzz: {e}"))?;
    if !status.success() {
        return Err(format!(
            "{t}: cargo afl fuzz failed ({status}); see {}",
            log_path.display()
        ));
    }
    let stats_path = out.join("default/fuzzer_stats");
    let text = std::fs::read_to_string(&stats_path).map_err(|e| format!("{}: {e}", stats_path.display()))?;
    let stats = parse_stats(&text);
    let get = |k: &str| stats.get(k).map_or("?", String::as_str);
    println!(
        "{t}: {} executions in {} s ({} exec/s), corpus {} inputs, edges {} of {} ({}), crashes {}, hangs {}",
        get("execs_done"),
        get("run_time"),
        get("execs_per_sec"),
        get("corpus_count"),
        get("edges_found"),
        get("total_edges"),
        get("bitmap_cvg"),
        get("saved_crashes"),
        get("saved_hangs")
    );
    let regressions = crate_dir.join("regressions").join(t);
    let mut new_files = 0;
    for (dir, prefix) in [("crashes", "crash"), ("hangs", "hang")] {
        for input in input_files(&out.join("default").join(dir))? {
            let data = std::fs::read(&input).map_err(|e| format!("{}: {e}", input.display()))?;
            let dest = regressions.join(format!("{prefix}-{:016x}", fnv1a(&data)));
            if !dest.exists() {
                std::fs::write(&dest, &data).map_err(|e| format!("{}: {e}", dest.display()))?;
                println!("{t}: new {prefix} saved as {}", dest.display());
                new_files += 1;
            }
        }
    }
    if o.update_corpus {
        update_corpus(root, cargo, &bin, &out.join("default/queue"), &corpus)?;
    }
    Ok(new_files)
}

/// Minimises `queue` with `afl-cmin` and makes it the committed corpus
/// (files `cov-<hash>`), keeping the hand-written `seed-*` inputs.
fn update_corpus(root: &Path, cargo: &str, bin: &Path, queue: &Path, corpus: &Path) -> Result<(), String> {
    let tmp = root.join("target/fuzz/cmin");
    let _ = std::fs::remove_dir_all(&tmp);
    let status = niced(cargo)
        .args(["afl", "cmin", "-i"])
        .arg(queue)
        .arg("-o")
        .arg(&tmp)
        .arg("--")
        .arg(bin)
        .env("AFL_SKIP_CPUFREQ", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map_err(|e| format!("cargo afl cmin: {e}"))?;
    if !status.success() {
        return Err(format!("cargo afl cmin failed ({status})"));
    }
    let mut minimised = input_files(&tmp)?;
    if minimised.is_empty() {
        // Seen with afl.rs 0.18's afl-cmin on these persistent-mode targets:
        // it records the binary's map but no trace per input. Keep the queue
        // entries AFL++ itself saved for new coverage instead.
        eprintln!("xtask fuzz: afl-cmin kept nothing; using the queue entries marked +cov");
        minimised = input_files(queue)?
            .into_iter()
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().contains("+cov"))
            })
            .collect();
    }
    for old in input_files(corpus)? {
        if old
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("cov-"))
        {
            std::fs::remove_file(&old).map_err(|e| format!("{}: {e}", old.display()))?;
        }
    }
    let mut kept = 0;
    for f in minimised {
        let data = std::fs::read(&f).map_err(|e| format!("{}: {e}", f.display()))?;
        let dest = corpus.join(format!("cov-{:016x}", fnv1a(&data)));
        std::fs::write(&dest, &data).map_err(|e| format!("{}: {e}", dest.display()))?;
        kept += 1;
    }
    println!(
        "corpus {}: {kept} minimised inputs (plus seed-* files)",
        corpus.display()
    );
    Ok(())
}

/// The input files in `dir` (AFL++'s README.txt and dot-files excluded); none if `dir` is absent.
fn input_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(Vec::new());
    };
    let mut v: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| {
            p.is_file()
                && p.file_name().is_some_and(|n| {
                    let n = n.to_string_lossy();
                    !n.starts_with('.') && n != "README.txt" && n != "README.md"
                })
        })
        .collect();
    v.sort();
    Ok(v)
}

/// `key : value` lines of AFL++'s `fuzzer_stats`.
fn parse_stats(text: &str) -> BTreeMap<String, String> {
    text.lines()
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .collect()
}

/// FNV-1a, 64 bit: a stable content hash for file names (std's hasher may
/// change between Rust releases).
fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(a: &[&str]) -> Vec<String> {
        a.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn options() {
        let o = parse(&args(&["--seconds", "600", "--target=urdf"])).unwrap();
        assert_eq!(o.seconds, 600);
        assert_eq!(o.targets, vec!["urdf".to_string()]);
        assert!(!o.update_corpus);
        assert_eq!(parse(&[]).unwrap().targets.len(), TARGETS.len());
        assert!(parse(&args(&["--target", "toml"]))
            .unwrap_err()
            .contains("unknown target"));
        assert!(parse(&args(&["--seconds", "0"])).is_err());
        assert!(parse(&args(&["--seconds"]))
            .unwrap_err()
            .contains("needs a value"));
    }

    #[test]
    fn stats_and_hash() {
        let s = parse_stats("start_time        : 1\nexecs_done        : 12345\nbitmap_cvg        : 4.20%\n");
        assert_eq!(s["execs_done"], "12345");
        assert_eq!(s["bitmap_cvg"], "4.20%");
        // FNV-1a test vectors (Fowler–Noll–Vo reference)
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
