//! The tidy summary table of a sweep (`armctl sweep`'s `summary.csv`): one
//! row per run, one column per
//! swept parameter and per metric, per-joint metrics as `name[j]` columns
//! (joints from 0), `status` and `error`. Numbers are written in Rust's
//! shortest round-trip form, so equal runs give equal bytes — what makes a
//! merged sharded sweep identical to the unsharded one. The first column,
//! `index`, is the run's position in the sweep's grid; shards and merges
//! sort by it.

use super::Job;
use crate::Summary;

/// Whole-run scalar metrics, in column order.
const SCALARS: &[&str] = &[
    "samples",
    "rms_hand_error_m",
    "max_hand_error_m",
    "final_hand_error_m",
    "rms_error_revolute_rad",
    "max_error_revolute_rad",
    "saturated_fraction",
    "actuator_work_j",
];

/// Per-joint metrics: whole run, first half, second half.
const PER_JOINT: &[&str] = &[
    "max_error_per_joint",
    "rms_error_first_half_per_joint",
    "rms_error_second_half_per_joint",
];

/// The columns of a sweep's table: fixed for the whole grid (not a shard),
/// so every shard writes the same header.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// Swept keys, in order of first appearance in the grid.
    pub params: Vec<String>,
    /// Largest joint count of the grid's robots.
    pub joints: usize,
}

impl Columns {
    /// The columns of `jobs`, whose robots have `joints[k]` joints.
    pub fn of(jobs: &[Job], joints: &[usize]) -> Columns {
        let mut params: Vec<String> = Vec::new();
        for j in jobs {
            for (k, _) in &j.overrides {
                if !params.contains(k) {
                    params.push(k.clone());
                }
            }
        }
        Columns {
            params,
            joints: joints.iter().copied().max().unwrap_or(0),
        }
    }

    /// The header line (with newline).
    pub fn header(&self) -> String {
        let mut h = vec!["index".to_string(), "name".to_string()];
        h.extend(self.params.iter().map(|p| field(p)));
        h.push("status".into());
        h.push("error".into());
        h.extend(SCALARS.iter().map(|s| s.to_string()));
        for m in PER_JOINT {
            h.extend((0..self.joints).map(|j| format!("{m}[{j}]")));
        }
        h.join(",") + "\n"
    }

    /// The row of run `index` (with newline): its summary, or why it could
    /// not be loaded or built (status `invalid`).
    pub fn row(&self, index: usize, job: &Job, result: Result<&Summary, &str>) -> String {
        let mut r = vec![index.to_string(), field(&job.label)];
        for p in &self.params {
            let v = job
                .overrides
                .iter()
                .rev()
                .find(|(k, _)| k == p)
                .map(|(_, v)| value(v))
                .unwrap_or_default();
            r.push(field(&v));
        }
        match result {
            Ok(s) => {
                r.push(s.status.to_string());
                r.push(field(s.error.as_deref().unwrap_or("")));
                let a = &s.all;
                r.push(s.samples.to_string());
                for x in [
                    a.rms_hand_error_m,
                    a.max_hand_error_m,
                    a.final_hand_error_m,
                    a.rms_error_revolute_rad,
                    a.max_error_revolute_rad,
                    a.saturated_fraction,
                    a.actuator_work_j,
                ] {
                    r.push(number(x));
                }
                for v in [
                    &a.max_error_per_joint,
                    &s.first_half.rms_error_per_joint,
                    &s.second_half.rms_error_per_joint,
                ] {
                    r.extend((0..self.joints).map(|j| v.get(j).map(|x| number(*x)).unwrap_or_default()));
                }
            }
            Err(e) => {
                r.push("invalid".into());
                r.push(field(e));
                r.extend(std::iter::repeat_n(
                    String::new(),
                    SCALARS.len() + PER_JOINT.len() * self.joints,
                ));
            }
        }
        r.join(",") + "\n"
    }
}

/// A TOML override value as a table cell: strings bare, numbers as written.
fn value(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(x) => number(*x),
        other => other.to_string(),
    }
}

/// Shortest round-trip form; empty for NaN so tools read a missing value.
fn number(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x:?}")
    }
}

/// A CSV field, quoted when it holds a comma, quote or line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The leading `index` of a table row (rows are written by [`Columns::row`],
/// so the index is never quoted).
pub fn row_index(line: &str) -> Option<usize> {
    line.split(',').next()?.parse().ok()
}

/// Why a `--shard` value is not `I/N` with 1 ≤ I ≤ N.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ShardError {
    /// No `/` in the value.
    #[error("expected I/N, e.g. 2/8")]
    NoSlash,
    /// `I` or `N` is not a whole number.
    #[error("`{0}` is not a whole number")]
    NotANumber(String),
    /// `I` is 0 or above `N`, or `N` is 0.
    #[error("shard {i}/{n}: need 1 ≤ I ≤ N")]
    OutOfRange {
        /// The shard asked for.
        i: usize,
        /// The number of shards.
        n: usize,
    },
}

/// `I/N` of `--shard`: shard `I` (1-based) of `N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), ShardError> {
    let (i, n) = s.split_once('/').ok_or(ShardError::NoSlash)?;
    let number = |x: &str| {
        x.trim()
            .parse::<usize>()
            .map_err(|_| ShardError::NotANumber(x.to_string()))
    };
    let (i, n) = (number(i)?, number(n)?);
    if n == 0 || i == 0 || i > n {
        return Err(ShardError::OutOfRange { i, n });
    }
    Ok((i, n))
}

/// Whether run `index` belongs to shard `I/N`: runs are dealt round-robin,
/// so every shard gets a similar mix of the grid.
pub fn in_shard(index: usize, (i, n): (usize, usize)) -> bool {
    index % n == i - 1
}

/// The seed of run `index` of a sweep with seed `sweep_seed`: SplitMix64 of
/// their combination, kept to 63 bits (a TOML integer). Depends on nothing
/// else, so a run gets the same seed in any shard.
pub fn run_seed(sweep_seed: u64, index: usize) -> u64 {
    let mut z = sweep_seed.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(index as u64 + 1));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) >> 1
}

/// Why shard tables cannot be joined ([`merge`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// A table has not even a header line.
    #[error("{table}: empty table")]
    Empty {
        /// The table's name (its file).
        table: String,
    },
    /// A table's header differs from the first table's.
    #[error("{table}: its columns differ from {first}'s: not shards of one sweep")]
    Columns {
        /// The table.
        table: String,
        /// The first table, whose header the others must have.
        first: String,
    },
    /// A row does not start with a run index.
    #[error("{table}:{line}: no run index")]
    NoIndex {
        /// The table.
        table: String,
        /// 1-based line.
        line: usize,
    },
    /// Two rows have the same run index.
    #[error("run {index} appears in two shards")]
    Duplicate {
        /// The grid index.
        index: usize,
    },
}

/// Joins shard tables `(name, text)`: equal headers required, rows sorted
/// by index, each index at most once.
pub fn merge(tables: &[(String, String)]) -> Result<String, MergeError> {
    let mut header: Option<(&str, &str)> = None;
    let mut rows: Vec<(usize, &str)> = Vec::new();
    for (name, text) in tables {
        let mut lines = text.lines();
        let h = lines
            .next()
            .ok_or_else(|| MergeError::Empty { table: name.clone() })?;
        match header {
            None => header = Some((name, h)),
            Some((first, h0)) if h0 != h => {
                return Err(MergeError::Columns {
                    table: name.clone(),
                    first: first.to_string(),
                })
            }
            Some(_) => {}
        }
        for (k, l) in lines.enumerate().filter(|(_, l)| !l.is_empty()) {
            let i = row_index(l).ok_or_else(|| MergeError::NoIndex {
                table: name.clone(),
                line: k + 2,
            })?;
            rows.push((i, l));
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(MergeError::Duplicate { index: w[0].0 });
    }
    let mut out = String::from(header.map_or("", |(_, h)| h));
    out.push('\n');
    for (_, l) in rows {
        out.push_str(l);
        out.push('\n');
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_grid() {
        for n in 1..6 {
            for index in 0..40 {
                let owners = (1..=n).filter(|&i| in_shard(index, (i, n))).count();
                assert_eq!(owners, 1);
            }
        }
        assert_eq!(parse_shard("2/8"), Ok((2, 8)));
        assert_eq!(parse_shard("0/8"), Err(ShardError::OutOfRange { i: 0, n: 8 }));
        assert_eq!(parse_shard("9/8"), Err(ShardError::OutOfRange { i: 9, n: 8 }));
        assert_eq!(parse_shard("1"), Err(ShardError::NoSlash));
        assert_eq!(parse_shard("a/8"), Err(ShardError::NotANumber("a".into())));
    }

    #[test]
    fn seeds_differ_per_run_and_fit_toml() {
        let s: Vec<u64> = (0..100).map(|i| run_seed(7, i)).collect();
        assert!(s.iter().all(|&x| x <= i64::MAX as u64));
        let mut d = s.clone();
        d.sort();
        d.dedup();
        assert_eq!(d.len(), s.len());
        assert_eq!(run_seed(7, 3), run_seed(7, 3));
        assert_ne!(run_seed(7, 3), run_seed(8, 3));
    }

    #[test]
    fn merge_sorts_and_checks() {
        let a = ("a".to_string(), "index,x\n2,c\n0,a\n".to_string());
        let b = ("b".to_string(), "index,x\n1,b\n".to_string());
        assert_eq!(merge(&[a.clone(), b]).unwrap(), "index,x\n0,a\n1,b\n2,c\n");
        let c = ("c".to_string(), "index,y\n1,b\n".to_string());
        assert!(merge(&[a.clone(), c]).is_err());
        assert_eq!(merge(&[a.clone(), a]), Err(MergeError::Duplicate { index: 0 }));
        assert_eq!(number(0.1), "0.1");
        assert_eq!(field("a,b"), "\"a,b\"");
    }
}
