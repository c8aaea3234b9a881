//! `cargo xtask`: project automation. Parses arguments, runs, sets the exit
//! status; everything else is in the library.

mod fuzz;

use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
cargo xtask — armctl project automation

USAGE:
    cargo xtask reproduce [--quick] [--out DIR] [--only ID...] [--jobs N] [--no-progress]
    cargo xtask list
    cargo xtask gains
    cargo xtask drives
    cargo xtask fuzz [--seconds N] [--target T]... [--update-corpus]

reproduce  runs both papers' experiments and writes REPORT.md, summary.json,
           figures/ and logs/ to DIR (default target/reproduce). Exit status 1
           if any experiment could not run (a claim that is not met is
           reported as FAIL, not an error); 2 on bad usage or unwritable output.
list       prints the experiment ids.
gains      prints the scenario gains and start configurations by the rules of
           xtask/src/gains.rs.
drives     derives the Stanford arm's DC-motor preset for the Koivo–Guo line
           (xtask/src/drives.rs) and prints it with the shipped preset's margins.
fuzz       runs the AFL++ fuzz targets of crates/armctl-fuzz (docs/fuzzing.md).";

fn parse(args: &[String]) -> Result<xtask::Options, String> {
    let mut opts = xtask::Options::new();
    let mut it = args.iter().peekable();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => opts.quick = true,
            "--no-progress" => opts.progress = false,
            "--out" => {
                let d = it.next().ok_or("--out needs a directory")?;
                opts.out_dir = PathBuf::from(d);
            }
            "--jobs" => {
                let n = it.next().ok_or("--jobs needs a number")?;
                let n: usize = n.parse().map_err(|_| format!("--jobs: `{n}` is not a number"))?;
                if n == 0 {
                    return Err("--jobs must be at least 1".into());
                }
                opts.threads = Some(n);
            }
            "--only" => {
                let mut any = false;
                while let Some(id) = it.next_if(|s| !s.starts_with("--")) {
                    opts.only
                        .extend(id.split(',').filter(|s| !s.is_empty()).map(String::from));
                    any = true;
                }
                if !any {
                    return Err("--only needs at least one experiment id".into());
                }
            }
            other => return Err(format!("unknown option `{other}`")),
        }
    }
    Ok(opts)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("gains") => match xtask::gains::scenario_gains() {
            Ok(rows) => {
                for (file, key, values) in rows {
                    let v: Vec<String> = values
                        .iter()
                        .map(|x| {
                            if key == "initial.q" {
                                format!("{x:.6}")
                            } else {
                                xtask::gains::format3(*x)
                            }
                        })
                        .collect();
                    println!("{file}: {key} = [{}]", v.join(", "));
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("xtask: error: {e}");
                ExitCode::FAILURE
            }
        },
        Some("drives") => match xtask::drives::koivo_guo_line_demand() {
            Ok(demand) => {
                print!("{}", xtask::drives::report(&demand));
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("xtask: error: {}", armctl_scenario::error_chain(&e));
                ExitCode::FAILURE
            }
        },
        Some("fuzz") => fuzz::main(&args[1..]),
        Some("list") => {
            for id in xtask::experiment_ids() {
                println!("{id}");
            }
            ExitCode::SUCCESS
        }
        Some("reproduce") => {
            let opts = match parse(&args[1..]) {
                Ok(o) => o,
                Err(msg) => {
                    eprintln!("xtask: error: {msg}\n\n{USAGE}");
                    return ExitCode::from(2);
                }
            };
            match xtask::reproduce(&opts) {
                Ok(summary) => {
                    let failed = summary.run_failures();
                    let not_passed = summary.claims_not_met();
                    let (met, claims) = summary.claims_met();
                    eprintln!(
                        "xtask: {met} of {claims} claims reproduced ({} entries with baselines and extras), {} could not run; {:.1} s; report: {}",
                        summary.experiments.len(),
                        failed.len(),
                        summary.wall_time_s,
                        opts.out_dir.join("REPORT.md").display()
                    );
                    if !not_passed.is_empty() {
                        eprintln!("xtask: claim not met: {}", not_passed.join(", "));
                    }
                    if failed.is_empty() {
                        ExitCode::SUCCESS
                    } else {
                        eprintln!("xtask: error: could not run: {}", failed.join(", "));
                        ExitCode::FAILURE
                    }
                }
                Err(e) => {
                    eprintln!("xtask: error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Some("help") | Some("--help") | Some("-h") => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        Some(other) => {
            eprintln!("xtask: error: unknown command `{other}`\n\n{USAGE}");
            ExitCode::from(2)
        }
        None => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}
