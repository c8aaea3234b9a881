//! The output directory of `run` and `sweep` (`--out DIR`), validated before
//! any work: not empty, not the filesystem root, not a file, writable. An
//! existing directory with files in it is refused unless `--force`, which
//! removes only the files an earlier armctl run listed in the directory's
//! manifest (`.armctl-outputs`); anything else in it is left alone. Every
//! file is written under a temporary name and renamed into place
//! ([`crate::io::Output`]), then recorded in the manifest.

use std::io::Write as _;
use std::path::{Component, Path, PathBuf};

use crate::io::Output;
use crate::CliError;

/// The manifest of the files armctl wrote into an output directory, one
/// relative path per line.
pub const MANIFEST: &str = ".armctl-outputs";

/// A validated, writable output directory.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
}

impl OutDir {
    /// Validates `path` and creates it if needed (nothing else is written).
    /// With `force`, the files listed in an existing manifest are removed
    /// first; without it, a directory that holds anything is refused.
    pub fn prepare(path: &Path, force: bool) -> Result<OutDir, CliError> {
        Self::open(path, if force { Reuse::Force } else { Reuse::Refuse })
    }

    /// Validates `path` like [`OutDir::prepare`] but keeps what is in it
    /// (`sweep --resume` continues the table an earlier run left).
    pub fn resume(path: &Path) -> Result<OutDir, CliError> {
        Self::open(path, Reuse::Keep)
    }

    fn open(path: &Path, reuse: Reuse) -> Result<OutDir, CliError> {
        let force = reuse == Reuse::Force;
        if path.as_os_str().is_empty() {
            return Err(CliError::usage(
                "--out: empty path (give a directory, e.g. --out out/run1)",
            ));
        }
        if path.as_os_str() == crate::io::STDIO {
            return Err(CliError::usage(
                "--out: `-` is not a directory (run and sweep write several files)",
            ));
        }
        if is_root(path) {
            return Err(CliError::usage(format!(
                "--out {}: refusing to write into the filesystem root",
                path.display()
            )));
        }
        if path.exists() && !path.is_dir() {
            return Err(CliError::io(path.display(), "exists and is not a directory"));
        }
        if path.is_dir() {
            if force {
                clear_own_files(path)?;
            }
            let others = entries(path)?;
            if !others.is_empty() && reuse == Reuse::Refuse {
                return Err(CliError::usage(format!(
                    "--out {}: the directory exists and is not empty ({} entries); choose a new \
                     directory, or pass --force to replace armctl's earlier outputs there",
                    path.display(),
                    others.len()
                )));
            }
        }
        std::fs::create_dir_all(path)
            .map_err(|e| CliError::io(path.display(), format!("cannot create: {e}")))?;
        // Writable? Find out now, not after the simulation.
        let probe = path.join(format!(".armctl-probe-{}", std::process::id()));
        std::fs::write(&probe, b"")
            .and_then(|()| std::fs::remove_file(&probe))
            .map_err(|e| CliError::io(path.display(), format!("not writable: {e}")))?;
        Ok(OutDir {
            path: path.to_path_buf(),
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Opens `name` (a relative path inside the directory) for writing under
    /// a temporary name; call [`OutDir::commit`] with the finished output.
    pub fn create(&self, name: &str) -> Result<Output, CliError> {
        let file = self.path.join(name);
        if let Some(parent) = file.parent() {
            std::fs::create_dir_all(parent).map_err(|e| CliError::io(parent.display(), e))?;
        }
        Output::create(&file)
    }

    /// Finishes `out` (rename into place) and records `name` in the manifest.
    pub fn commit(&self, name: &str, out: Output) -> Result<(), CliError> {
        self.record(name)?;
        out.finish()
    }

    /// Writes `name` with `write`, which is given the temporary path to
    /// write to (for writers that take a path, like the figures); renamed
    /// into place when `write` succeeds, removed when it fails.
    pub fn write_with<E: std::fmt::Display>(
        &self,
        name: &str,
        write: impl FnOnce(&Path) -> Result<(), E>,
    ) -> Result<(), CliError> {
        let file = self.path.join(name);
        let tmp = crate::io::temporary_name(&file);
        self.record(name)?;
        if let Err(e) = write(&tmp) {
            let _ = std::fs::remove_file(&tmp);
            return Err(CliError::io(file.display(), e));
        }
        std::fs::rename(&tmp, &file).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            CliError::io(file.display(), format!("cannot rename into place: {e}"))
        })
    }

    /// Records `name` in the manifest (for files written by other code,
    /// e.g. figures); recorded before the file exists, so an interrupted
    /// write is still cleared by the next `--force`.
    pub fn record(&self, name: &str) -> Result<(), CliError> {
        let manifest = self.path.join(MANIFEST);
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&manifest)
            .map_err(|e| CliError::io(manifest.display(), e))?;
        writeln!(f, "{name}").map_err(|e| CliError::io(manifest.display(), e))
    }
}

/// What to do with an existing, non-empty output directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Reuse {
    Refuse,
    Force,
    Keep,
}

/// `/`, or a path that resolves to it (`/..`, `//`).
fn is_root(path: &Path) -> bool {
    let resolved = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    resolved.parent().is_none() && resolved.has_root()
}

/// The entries of `dir` (names), ignoring nothing: a hidden file counts.
fn entries(dir: &Path) -> Result<Vec<String>, CliError> {
    let rd = std::fs::read_dir(dir).map_err(|e| CliError::io(dir.display(), format!("cannot list: {e}")))?;
    Ok(rd
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect())
}

/// A manifest line that names a file strictly inside the directory.
fn safe_relative(line: &str) -> Option<&Path> {
    let p = Path::new(line);
    let ok = !line.is_empty() && p.components().all(|c| matches!(c, Component::Normal(_)));
    ok.then_some(p)
}

/// Removes the files the manifest lists (and their temporary names), then
/// the manifest and any directory left empty by that; leaves everything
/// else.
fn clear_own_files(dir: &Path) -> Result<(), CliError> {
    let manifest = dir.join(MANIFEST);
    let Ok(text) = std::fs::read_to_string(&manifest) else {
        return Ok(());
    };
    let mut parents = Vec::new();
    for rel in text.lines().filter_map(safe_relative) {
        let file = dir.join(rel);
        for f in [crate::io::temporary_name(&file), file.clone()] {
            match std::fs::symlink_metadata(&f) {
                Ok(m) if m.is_file() => std::fs::remove_file(&f)
                    .map_err(|e| CliError::io(f.display(), format!("cannot remove: {e}")))?,
                _ => {}
            }
        }
        let mut p = rel.parent();
        while let Some(d) = p.filter(|d| !d.as_os_str().is_empty()) {
            parents.push(dir.join(d));
            p = d.parent();
        }
    }
    std::fs::remove_file(&manifest)
        .map_err(|e| CliError::io(manifest.display(), format!("cannot remove: {e}")))?;
    parents.sort_by_key(|p| std::cmp::Reverse(p.components().count()));
    parents.dedup();
    for p in parents {
        let _ = std::fs::remove_dir(p); // only succeeds when empty
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("armctl-outdir-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn refuses_empty_root_stdio_and_files() {
        assert_eq!(OutDir::prepare(Path::new(""), false).unwrap_err().exit_code(), 2);
        assert_eq!(OutDir::prepare(Path::new("/"), true).unwrap_err().exit_code(), 2);
        assert_eq!(
            OutDir::prepare(Path::new("/.."), true).unwrap_err().exit_code(),
            2
        );
        assert_eq!(OutDir::prepare(Path::new("-"), false).unwrap_err().exit_code(), 2);
        let d = tmp("file");
        std::fs::create_dir_all(&d).unwrap();
        let f = d.join("x");
        std::fs::write(&f, "x").unwrap();
        let e = OutDir::prepare(&f, true).unwrap_err();
        assert_eq!(e.exit_code(), 5);
        assert!(e.to_string().contains("not a directory"), "{e}");
    }

    #[test]
    fn force_clears_only_listed_files() {
        let d = tmp("force");
        let out = OutDir::prepare(&d, false).unwrap();
        let mut o = out.create("log.csv").unwrap();
        o.write_str("t\n0\n").unwrap();
        out.commit("log.csv", o).unwrap();
        let mut o = out.create("logs/run-0.csv").unwrap();
        o.write_str("t\n").unwrap();
        out.commit("logs/run-0.csv", o).unwrap();
        std::fs::write(d.join("notes.txt"), "mine").unwrap();
        // a hostile manifest line must not reach outside
        out.record("../outside.txt").unwrap();
        let outside = d.parent().unwrap().join("outside.txt");
        let had_outside = outside.exists();

        let e = OutDir::prepare(&d, false).unwrap_err();
        assert!(e.to_string().contains("--force"), "{e}");
        OutDir::prepare(&d, true).unwrap();
        assert!(!d.join("log.csv").exists() && !d.join("logs").exists());
        assert!(!d.join(MANIFEST).exists());
        assert_eq!(std::fs::read_to_string(d.join("notes.txt")).unwrap(), "mine");
        assert_eq!(outside.exists(), had_outside);
    }

    #[test]
    fn unwritable_is_found_before_work() {
        let e = OutDir::prepare(Path::new("/proc/armctl-out"), false).unwrap_err();
        assert_eq!(e.exit_code(), 5, "{e}");
        assert!(e.to_string().contains("/proc/armctl-out"), "{e}");
    }
}
