//! The armctl side of `cargo xtask bench`: build every criterion benchmark
//! binary of the workspace in the bench profile (refusing anything built
//! without optimisation or with debug assertions), list each binary's
//! benchmarks (`--list`, so new benchmarks appear without editing xtask),
//! run a set of them with short, fixed criterion times and read back the
//! medians criterion writes (`new/estimates.json` beside `benchmark.json`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use super::Options;

/// One criterion benchmark executable.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BenchBinary {
    /// Cargo package (`armctl-dynamics`).
    pub package: String,
    /// Bench target (`dynamics`).
    pub name: String,
    pub exe: PathBuf,
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// `cargo bench --workspace --no-run`, in the bench profile; the
/// benchmark executables it produced.
pub(crate) fn build(root: &Path, opts: &Options) -> Result<Vec<BenchBinary>, String> {
    let mut cmd = Command::new(cargo());
    cmd.current_dir(root)
        .args([
            "bench",
            "--workspace",
            "--bench",
            "*",
            "--no-run",
            "--locked",
            "--message-format=json-render-diagnostics",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit());
    if opts.native {
        let flags = std::env::var("RUSTFLAGS").unwrap_or_default();
        cmd.env("RUSTFLAGS", format!("{flags} -C target-cpu=native").trim())
            .env("CARGO_TARGET_DIR", root.join("target/bench-native"));
    }
    eprintln!("xtask bench: building the benchmarks (cargo bench --workspace --no-run)");
    let out = cmd.output().map_err(|e| format!("cannot run cargo: {e}"))?;
    if !out.status.success() {
        return Err("cargo bench --no-run failed (see the compiler output above)".into());
    }
    parse_build(&String::from_utf8_lossy(&out.stdout))
}

/// The bench executables in cargo's JSON messages; an error if any was
/// built without optimisation or with debug assertions.
pub(crate) fn parse_build(messages: &str) -> Result<Vec<BenchBinary>, String> {
    let mut found = Vec::new();
    for line in messages.lines() {
        let Ok(v) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        if v["reason"] != "compiler-artifact" {
            continue;
        }
        let kinds = v["target"]["kind"].as_array().cloned().unwrap_or_default();
        if !kinds.iter().any(|k| k == "bench") {
            continue;
        }
        let Some(exe) = v["executable"].as_str() else {
            continue;
        };
        let name = v["target"]["name"].as_str().unwrap_or("?").to_string();
        let opt = v["profile"]["opt_level"].as_str().unwrap_or("?");
        let debug_assertions = v["profile"]["debug_assertions"].as_bool().unwrap_or(true);
        if opt == "0" || debug_assertions {
            return Err(format!(
                "refusing to benchmark a debug build: bench `{name}` has opt-level {opt}, debug assertions {debug_assertions} \
                 (check CARGO_PROFILE_BENCH_* and [profile.bench] in Cargo.toml)"
            ));
        }
        // package_id: "path+file:///…/crates/armctl-dynamics#0.1.0" or "… armctl-dynamics 0.1.0 (…)".
        let id = v["package_id"].as_str().unwrap_or("");
        let package = package_name(id);
        found.push(BenchBinary {
            package,
            name,
            exe: PathBuf::from(exe),
        });
    }
    if found.is_empty() {
        return Err("cargo built no benchmark executables".into());
    }
    found.sort_by(|a, b| (&a.package, &a.name).cmp(&(&b.package, &b.name)));
    Ok(found)
}

/// The package name in a cargo package id: `path+file:///…/NAME#VERSION`,
/// `registry+…#NAME@VERSION`, or the older `NAME VERSION (SOURCE)`.
fn package_name(id: &str) -> String {
    match id.rsplit_once('#') {
        Some((_, tail)) if tail.contains('@') => tail.split('@').next().unwrap_or(tail).to_string(),
        Some((path, _)) => path.rsplit('/').next().unwrap_or(path).to_string(),
        None => id.split_whitespace().next().unwrap_or(id).to_string(),
    }
}

/// Criterion settings of one `xtask bench` run.
pub(crate) struct Criterion {
    home: PathBuf,
    args: Vec<String>,
}

impl Criterion {
    /// Short fixed times: the whole bench takes minutes, and every
    /// benchmark sits next to its peer in time.
    pub(crate) fn new(home: &Path, quick: bool) -> Criterion {
        let (warm, measure, samples) = if quick {
            ("0.2", "0.5", "10")
        } else {
            ("0.5", "1.5", "30")
        };
        Criterion {
            home: home.to_path_buf(),
            args: vec![
                "--warm-up-time".into(),
                warm.into(),
                "--measurement-time".into(),
                measure.into(),
                "--sample-size".into(),
                samples.into(),
            ],
        }
    }

    /// The discarded warm-up pass.
    pub(crate) fn warm_up(home: &Path) -> Criterion {
        Criterion {
            home: home.to_path_buf(),
            args: [
                "--warm-up-time",
                "0.1",
                "--measurement-time",
                "0.2",
                "--sample-size",
                "10",
            ]
            .map(String::from)
            .to_vec(),
        }
    }

    /// The benchmark ids of `b` (criterion's `--list`), those containing
    /// `filter` if given.
    pub(crate) fn list(&self, b: &BenchBinary, filter: Option<&str>) -> Result<Vec<String>, String> {
        let out = Command::new(&b.exe)
            .arg("--list")
            .env("CRITERION_HOME", &self.home)
            .stderr(Stdio::inherit())
            .output()
            .map_err(|e| format!("{}: {e}", b.exe.display()))?;
        if !out.status.success() {
            return Err(format!("{}/{}: --list failed", b.package, b.name));
        }
        Ok(parse_list(&String::from_utf8_lossy(&out.stdout))
            .into_iter()
            .filter(|id| filter.is_none_or(|f| id.contains(f)))
            .collect())
    }

    /// Runs exactly `ids` of `b`; their criterion medians (ns).
    pub(crate) fn run(&self, b: &BenchBinary, ids: &[String]) -> Result<BTreeMap<String, f64>, String> {
        if self.home.exists() {
            std::fs::remove_dir_all(&self.home).map_err(|e| format!("{}: {e}", self.home.display()))?;
        }
        let pattern = format!(
            "^({})$",
            ids.iter().map(|s| regex_escape(s)).collect::<Vec<_>>().join("|")
        );
        let out = Command::new(&b.exe)
            .arg("--bench")
            .args(&self.args)
            .arg(&pattern)
            .env("CRITERION_HOME", &self.home)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .output()
            .map_err(|e| format!("{}: {e}", b.exe.display()))?;
        if !out.status.success() {
            let err = String::from_utf8_lossy(&out.stderr);
            return Err(format!("exit status {}: {}", out.status, err.trim()));
        }
        let medians = read_medians(&self.home)?;
        let missing: Vec<&String> = ids.iter().filter(|id| !medians.contains_key(*id)).collect();
        if !missing.is_empty() {
            return Err(format!("no criterion estimate for {missing:?}"));
        }
        Ok(medians.into_iter().filter(|(id, _)| ids.contains(id)).collect())
    }
}

/// Criterion's `--list` output: `ID: benchmark` lines.
pub(crate) fn parse_list(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.strip_suffix(": benchmark"))
        .map(str::to_string)
        .collect()
}

/// Escapes regex metacharacters (criterion's filter is a regex).
pub(crate) fn regex_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        if "\\.+*?()|[]{}^$#&-~".contains(c) {
            o.push('\\');
        }
        o.push(c);
    }
    o
}

/// Every `new/benchmark.json` under `home`: its `full_id` → the median
/// point estimate of the sibling `estimates.json` (ns).
fn read_medians(home: &Path) -> Result<BTreeMap<String, f64>, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![home.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().is_some_and(|n| n == "benchmark.json")
                && p.parent().and_then(Path::file_name).is_some_and(|n| n == "new")
            {
                let read = |f: &Path| -> Result<serde_json::Value, String> {
                    let t = std::fs::read_to_string(f).map_err(|e| format!("{}: {e}", f.display()))?;
                    serde_json::from_str(&t).map_err(|e| format!("{}: {e}", f.display()))
                };
                let b = read(&p)?;
                let est = read(&p.with_file_name("estimates.json"))?;
                if let (Some(id), Some(median)) =
                    (b["full_id"].as_str(), est["median"]["point_estimate"].as_f64())
                {
                    out.insert(id.to_string(), median);
                }
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn list_and_escape() {
        let ids = parse_list("ur5/rnea: benchmark\n\nik_puma560/DLS (1 rad): benchmark\nnoise\n");
        assert_eq!(ids, ["ur5/rnea", "ik_puma560/DLS (1 rad)"]);
        assert_eq!(regex_escape("a (b) + c/d.e"), "a \\(b\\) \\+ c/d\\.e");
    }

    #[test]
    fn build_messages_are_parsed_and_debug_builds_refused() {
        let art = |opt: &str, da: bool| {
            format!(
                r#"{{"reason":"compiler-artifact","package_id":"path+file:///x/crates/armctl-dynamics#0.1.0","target":{{"kind":["bench"],"name":"dynamics"}},"profile":{{"opt_level":"{opt}","debug_assertions":{da}}},"executable":"/x/target/release/deps/dynamics-1"}}"#
            )
        };
        let lib = r#"{"reason":"compiler-artifact","target":{"kind":["lib"],"name":"x"},"executable":null}"#;
        let got = parse_build(&format!("{lib}\n{}\n", art("3", false))).unwrap();
        assert_eq!(got.len(), 1);
        assert_eq!(
            (got[0].package.as_str(), got[0].name.as_str()),
            ("armctl-dynamics", "dynamics")
        );
        assert!(parse_build(&art("0", false)).unwrap_err().contains("debug build"));
        assert!(parse_build(&art("3", true)).unwrap_err().contains("debug build"));
        assert!(parse_build(lib).is_err());
        assert_eq!(package_name("registry+https://x#serde@1.0.1"), "serde");
        assert_eq!(package_name("armctl-sim 0.1.0 (path+file:///x)"), "armctl-sim");
    }
}
