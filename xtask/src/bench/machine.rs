//! Where and with what `cargo xtask bench` measured ([`Machine`]): CPU
//! model and cores, load average and CPU-busy share before and after,
//! compiler, bench profile, commit, date, options, run time.

use std::path::Path;
use std::process::Command;

use super::Options;

/// Where and with what the numbers were taken.
#[derive(Debug, Clone)]
pub(crate) struct Machine {
    pub cpu: String,
    pub cores: usize,
    pub load_start: String,
    pub load_end: String,
    /// Share of all CPU time spent busy (by anything, this process sleeps)
    /// over one second just before measuring, and just after; `None`
    /// without `/proc/stat`.
    pub busy_start: Option<f64>,
    pub busy_end: Option<f64>,
    pub rustc: String,
    pub profile: String,
    pub commit: String,
    pub date: String,
    pub options: String,
    pub native: bool,
    pub seconds: f64,
}

impl Machine {
    pub(crate) fn probe(root: &Path, opts: &Options) -> Machine {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|t| {
                t.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split_once(':'))
                    .map(|(_, v)| v.trim().to_string())
            })
            .unwrap_or_else(|| "unknown CPU".into());
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let profile = std::fs::read_to_string(root.join("Cargo.toml"))
            .ok()
            .and_then(|t| {
                let start = t.find("[profile.bench]")?;
                let body = &t[start + "[profile.bench]".len()..];
                let end = body.find("\n[").unwrap_or(body.len());
                Some(
                    body[..end]
                        .lines()
                        .map(str::trim)
                        .filter(|l| !l.is_empty() && !l.starts_with('#'))
                        .collect::<Vec<_>>()
                        .join(", "),
                )
            })
            .unwrap_or_else(|| "?".into());
        let dirty = command(root, "git", &["status", "--porcelain"]).is_some_and(|s| !s.trim().is_empty());
        let commit = command(root, "git", &["rev-parse", "--short", "HEAD"])
            .map(|c| {
                format!(
                    "{}{}",
                    c.trim(),
                    if dirty { " (uncommitted changes)" } else { "" }
                )
            })
            .unwrap_or_else(|| "?".into());
        Machine {
            cpu,
            cores,
            load_start: load_average(),
            load_end: String::new(),
            busy_start: None,
            busy_end: None,
            rustc: command(root, "rustc", &["-V"]).map_or_else(|| "rustc ?".into(), |s| s.trim().to_string()),
            profile: format!("bench = {{{profile}}}"),
            commit,
            date: utc_now(),
            options: format!(
                "{} round(s){}{}{}",
                opts.rounds,
                if opts.quick { ", --quick" } else { "" },
                opts.filter
                    .as_ref()
                    .map_or(String::new(), |f| format!(", --filter {f}")),
                if opts.native {
                    ", --native (target-cpu=native)"
                } else {
                    ""
                }
            ),
            native: opts.native,
            seconds: 0.0,
        }
    }

    /// Re-reads the load average once the build is done, just before the
    /// first measurement.
    pub(crate) fn measure_started(&mut self) {
        self.load_start = load_average();
        self.busy_start = busy_fraction();
    }

    pub(crate) fn finish(&mut self, seconds: f64) {
        self.load_end = load_average();
        self.busy_end = busy_fraction();
        self.seconds = seconds;
    }

    /// Others were using the CPU when the measurements started: more than a
    /// quarter of it busy over the one-second sample while this process
    /// slept (without `/proc/stat`: a 1-minute load average above the core
    /// count). The load average alone cannot tell: right after the build it
    /// still counts the build.
    pub(crate) fn loaded(&self) -> bool {
        if let Some(busy) = self.busy_start {
            return busy > 0.25;
        }
        let one: f64 = self
            .load_start
            .split_whitespace()
            .next()
            .and_then(|x| x.parse().ok())
            .unwrap_or(0.0);
        one > self.cores as f64
    }
}

fn command(root: &Path, exe: &str, args: &[&str]) -> Option<String> {
    let out = Command::new(exe).args(args).current_dir(root).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).to_string())
}

/// Busy share of all CPUs over one second (`/proc/stat`'s first line:
/// everything but idle and iowait over the total).
fn busy_fraction() -> Option<f64> {
    fn sample() -> Option<(u64, u64)> {
        let t = std::fs::read_to_string("/proc/stat").ok()?;
        let line = t.lines().next()?.strip_prefix("cpu ")?;
        let v: Vec<u64> = line.split_whitespace().filter_map(|x| x.parse().ok()).collect();
        let total: u64 = v.iter().take(8).sum();
        let idle = v.get(3)? + v.get(4).copied().unwrap_or(0);
        Some((total, idle))
    }
    let (t0, i0) = sample()?;
    std::thread::sleep(std::time::Duration::from_secs(1));
    let (t1, i1) = sample()?;
    let dt = t1.checked_sub(t0).filter(|d| *d > 0)?;
    Some(1.0 - (i1.saturating_sub(i0)) as f64 / dt as f64)
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|t| t.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "?".into())
}

/// `YYYY-MM-DD HH:MM UTC` from the system clock (civil-from-days).
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates() {
        let d = utc_now();
        assert!(d.len() == 20 && d.ends_with(" UTC") && d.starts_with("20"), "{d}");
    }
}
