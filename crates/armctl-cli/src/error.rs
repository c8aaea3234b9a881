//! The CLI's error: a message and the exit status it maps to.

use std::fmt;

/// A failed command.
#[derive(Debug)]
pub enum CliError {
    /// Wrong arguments (exit status 2).
    Usage(String),
    /// The command ran and failed: bad input file, invalid model, diverged run (exit status 1).
    Failed(String),
}

impl CliError {
    /// A usage error.
    pub fn usage(msg: String) -> Self {
        CliError::Usage(msg)
    }
    /// A failure with a message naming what went wrong.
    pub fn failed(msg: impl fmt::Display) -> Self {
        CliError::Failed(msg.to_string())
    }
    /// A failure from an error and its whole `source()` chain, on one line.
    pub fn chain(e: &(dyn std::error::Error + 'static)) -> Self {
        let mut msg = e.to_string();
        let mut cur = e.source();
        while let Some(s) = cur {
            msg.push_str(": ");
            msg.push_str(&s.to_string());
            cur = s.source();
        }
        CliError::Failed(msg)
    }
    /// The process exit status for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) => 2,
            CliError::Failed(_) => 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(m) | CliError::Failed(m) => f.write_str(m),
        }
    }
}

/// Minimal flag parsing shared by the subcommands: `--name value` pairs and positionals.
pub struct Args {
    /// Positional arguments in order.
    pub positional: Vec<String>,
    flags: Vec<(String, String)>,
}

impl Args {
    /// Parses `args`; every `--flag` takes one value; unknown flags are errors.
    pub fn parse(args: &[String], known_flags: &[&str]) -> Result<Args, CliError> {
        let mut positional = Vec::new();
        let mut flags = Vec::new();
        let mut it = args.iter();
        while let Some(a) = it.next() {
            if let Some(name) = a.strip_prefix("--") {
                if !known_flags.contains(&name) {
                    return Err(CliError::usage(format!("unknown option `--{name}`")));
                }
                let value = it
                    .next()
                    .ok_or_else(|| CliError::usage(format!("option `--{name}` needs a value")))?;
                flags.push((name.to_string(), value.clone()));
            } else {
                positional.push(a.clone());
            }
        }
        Ok(Args { positional, flags })
    }
    /// The value of `--name`, if given.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.flags
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
    /// The value of `--name`, or a usage error.
    pub fn require(&self, name: &str) -> Result<&str, CliError> {
        self.get(name)
            .ok_or_else(|| CliError::usage(format!("missing required option `--{name}`")))
    }
}
