//! Where the CLI reads and writes: `-` means standard input or output, a
//! file written by armctl appears under its final name only once complete
//! (written to a temporary name beside it, then renamed), and messages on
//! stderr never panic, whatever stderr is connected to.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Read, Write};
use std::path::{Path, PathBuf};

use crate::CliError;

/// The path argument that means standard input or output.
pub const STDIO: &str = "-";

/// Reads a whole text input: a file, or standard input for `-`. Errors name
/// the file (or `<stdin>`).
pub fn read_text(path: &Path) -> Result<String, CliError> {
    if path.as_os_str() == STDIO {
        let mut s = String::new();
        std::io::stdin()
            .lock()
            .read_to_string(&mut s)
            .map_err(|e| CliError::io("<stdin>", format!("cannot read: {e}")))?;
        Ok(s)
    } else {
        std::fs::read_to_string(path).map_err(|e| CliError::io(path.display(), format!("cannot read: {e}")))
    }
}

/// The name an input is called by in messages: the path, or `<stdin>`.
pub fn input_name(path: &Path) -> String {
    if path.as_os_str() == STDIO {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    }
}

/// A text output: standard output, or a file written under a temporary name
/// and renamed into place by [`Output::finish`]. Dropped without `finish`
/// (an error on the way), the temporary file is removed, so a failed run
/// never leaves a file that looks complete.
pub struct Output {
    sink: BufWriter<Box<dyn Write>>,
    file: Option<(PathBuf, PathBuf)>,
}

impl Output {
    /// Opens `path` for writing; `-` is standard output.
    pub fn create(path: &Path) -> Result<Output, CliError> {
        if path.as_os_str() == STDIO {
            return Ok(Output {
                sink: BufWriter::new(Box::new(std::io::stdout().lock())),
                file: None,
            });
        }
        let tmp = temporary_name(path);
        let f =
            File::create(&tmp).map_err(|e| CliError::io(path.display(), format!("cannot create: {e}")))?;
        Ok(Output {
            sink: BufWriter::new(Box::new(f)),
            file: Some((tmp, path.to_path_buf())),
        })
    }

    /// Writes `text`.
    pub fn write_str(&mut self, text: &str) -> Result<(), CliError> {
        self.sink.write_all(text.as_bytes()).map_err(|e| self.error(e))
    }

    fn error(&self, e: std::io::Error) -> CliError {
        match &self.file {
            None => CliError::stdout(e),
            Some((_, path)) => CliError::io(path.display(), format!("cannot write: {e}")),
        }
    }

    /// Flushes, and moves a file output to its final name.
    pub fn finish(mut self) -> Result<(), CliError> {
        self.sink.flush().map_err(|e| self.error(e))?;
        if let Some((tmp, path)) = self.file.take() {
            std::fs::rename(&tmp, &path).map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                CliError::io(path.display(), format!("cannot rename into place: {e}"))
            })?;
        }
        Ok(())
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.sink.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.sink.flush()
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if let Some((tmp, _)) = self.file.take() {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// `dir/.STEM.partial.EXT`: the temporary name of `dir/STEM.EXT` while it is
/// written. Hidden, and marked `partial`, so it is never mistaken for a
/// finished file; the extension is kept because some writers (the PNG and
/// SVG figures) choose the format by it.
pub fn temporary_name(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_string());
    let name = match path.extension() {
        Some(ext) => format!(".{stem}.partial.{}", ext.to_string_lossy()),
        None => format!(".{stem}.partial"),
    };
    path.with_file_name(name)
}

/// Prints text to standard output; a closed pipe ends the program quietly
/// ([`CliError::StdoutClosed`]).
pub fn print(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(CliError::stdout)
}

/// Messages around a command's output: warnings on stderr always (write
/// errors ignored: a closed stderr must not stop or crash a run), the
/// progress bar and the result line of `run`/`sweep` unless `--quiet`.
#[derive(Debug, Clone, Copy)]
pub struct Messages {
    /// `--quiet` was given.
    pub quiet: bool,
}

impl Messages {
    /// `armctl: warning: {msg}`, printed even with `--quiet`.
    pub fn warning(&self, msg: impl std::fmt::Display) {
        let _ = writeln!(std::io::stderr().lock(), "armctl: warning: {msg}");
    }
    /// The one-line result of `run` or `sweep`, on stdout, unless `--quiet`.
    pub fn result(&self, msg: impl std::fmt::Display) -> Result<(), CliError> {
        if self.quiet {
            return Ok(());
        }
        print(&format!("{msg}\n"))
    }
    /// Whether to draw a progress bar: not with `--quiet`, and only when
    /// stderr is a terminal (a redirected log gets no `\r` lines).
    pub fn progress(&self) -> bool {
        !self.quiet && std::io::stderr().is_terminal()
    }
}
