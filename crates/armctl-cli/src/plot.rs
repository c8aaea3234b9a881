//! `armctl plot TABLE.csv --y COLS [--y COLS]... [--x COL] [--by COL] --out FIG`:
//! a figure from any CSV armctl writes, drawn by `armctl-plot` (the code
//! the run and reproduce figures use). For a run log: columns against time
//! (`--x t`, the default), one panel per `--y`, comma-separated columns in
//! one panel. For a sweep's `summary.csv`: a metric against a swept
//! parameter (`--x controller.period_s --y rms_hand_error_m`), one line per
//! value of a second parameter (`--by plant.payload_lb`). PNG or SVG by the
//! extension of `--out`; the file appears only once complete.

use std::path::{Path, PathBuf};

use armctl_plot::{Figure, Panel, Series};

use crate::CliError;

/// Arguments of `armctl plot`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    armctl plot out/run/log.csv --y q_0,qref_0 --y u_0,ua_0 --out joint0.png\n  \
    armctl plot out/sweep/summary.csv --x controller.period_s --y rms_hand_error_m \\\n      \
    --by plant.payload_lb --out period.svg")]
pub struct PlotArgs {
    /// A CSV file with a header line: a run's log.csv or a sweep's summary.csv; `-` reads stdin.
    #[arg(value_name = "TABLE")]
    table: PathBuf,
    /// Columns of one panel, comma-separated (repeatable: one panel each).
    #[arg(long, value_name = "COL[,COL...]", required = true)]
    y: Vec<String>,
    /// The x column [default: t].
    #[arg(long, value_name = "COL", default_value = "t")]
    x: String,
    /// One line per value of this column (e.g. a second swept parameter).
    #[arg(long, value_name = "COL")]
    by: Option<String>,
    /// The figure file: .png or .svg.
    #[arg(short, long, value_name = "FIG")]
    out: PathBuf,
    /// Figure title [default: the table's file name].
    #[arg(long)]
    title: Option<String>,
}

/// Runs the subcommand.
pub fn main(args: PlotArgs) -> Result<(), CliError> {
    let ext = args
        .out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if ext != "png" && ext != "svg" {
        return Err(CliError::usage(format!(
            "--out {}: the figure must end in .png or .svg",
            args.out.display()
        )));
    }
    let name = crate::io::input_name(&args.table);
    let text = crate::io::read_text(&args.table)?;
    let table = Table::parse(&text).map_err(|e| CliError::input(format!("{name}: {e}")))?;
    let x = table
        .column(&args.x)
        .map_err(|e| CliError::input(format!("{name}: --x: {e}")))?;
    let by = match &args.by {
        Some(c) => Some((
            c.as_str(),
            table
                .text_column(c)
                .map_err(|e| CliError::input(format!("{name}: --by: {e}")))?,
        )),
        None => None,
    };
    let title = args.title.clone().unwrap_or_else(|| name.clone());
    let mut fig = Figure::new(title, args.x.clone());
    for group in &args.y {
        let cols: Vec<&str> = group
            .split(',')
            .map(str::trim)
            .filter(|c| !c.is_empty())
            .collect();
        let mut panel = Panel::new(cols.join(", "));
        for c in &cols {
            let y = table
                .column(c)
                .map_err(|e| CliError::input(format!("{name}: --y: {e}")))?;
            match &by {
                None => {
                    let (xs, ys) = points(&x, &y, |_| true);
                    panel = panel.series(Series::new(
                        if cols.len() > 1 {
                            c.to_string()
                        } else {
                            String::new()
                        },
                        xs,
                        ys,
                    ));
                }
                Some((by_name, values)) => {
                    let mut distinct: Vec<&str> = Vec::new();
                    for v in values {
                        if !distinct.contains(&v.as_str()) {
                            distinct.push(v);
                        }
                    }
                    for v in distinct {
                        let (xs, ys) = points(&x, &y, |i| values[i] == v);
                        let label = if cols.len() > 1 {
                            format!("{c}, {by_name} = {v}")
                        } else {
                            format!("{by_name} = {v}")
                        };
                        panel = panel.series(Series::new(label, xs, ys));
                    }
                }
            }
        }
        fig = fig.panel(panel);
    }
    let h = 100 + 260 * args.y.len() as u32;
    let fig = fig.size(1000, h);
    write_figure(&fig, &args.out, &ext)
}

/// The finite (x, y) points of the selected rows, sorted by x (sweep rows
/// come in grid order, not in order of the swept value).
fn points(x: &[f64], y: &[f64], keep: impl Fn(usize) -> bool) -> (Vec<f64>, Vec<f64>) {
    let mut p: Vec<(f64, f64)> = (0..x.len())
        .filter(|&i| keep(i) && x[i].is_finite() && y[i].is_finite())
        .map(|i| (x[i], y[i]))
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    p.into_iter().unzip()
}

fn write_figure(fig: &Figure, out: &Path, ext: &str) -> Result<(), CliError> {
    let tmp = crate::io::temporary_name(out);
    let saved = if ext == "png" {
        fig.save_png(&tmp)
    } else {
        fig.save_svg(&tmp)
    };
    if let Err(e) = saved {
        let _ = std::fs::remove_file(&tmp);
        // an empty series, a column with no finite value: the data's fault
        return Err(match e {
            armctl_plot::PlotError::Io { .. } => CliError::io(out.display(), e),
            _ => CliError::input(format!("{}: {e}", out.display())),
        });
    }
    std::fs::rename(&tmp, out).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        CliError::io(out.display(), format!("cannot rename into place: {e}"))
    })
}

/// A CSV table held as text cells.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn parse(text: &str) -> Result<Table, String> {
        let mut lines = text.lines().filter(|l| !l.is_empty());
        let header = split(lines.next().ok_or("empty table: no header line")?);
        let mut rows = Vec::new();
        for (k, l) in lines.enumerate() {
            let r = split(l);
            if r.len() != header.len() {
                return Err(format!(
                    "line {}: {} fields, the header has {}",
                    k + 2,
                    r.len(),
                    header.len()
                ));
            }
            rows.push(r);
        }
        Ok(Table { header, rows })
    }

    fn index(&self, name: &str) -> Result<usize, String> {
        self.header.iter().position(|h| h == name).ok_or_else(|| {
            let mut cols = self.header.join(", ");
            if cols.len() > 400 {
                cols.truncate(400);
                cols.push_str(", …");
            }
            format!("no column `{name}` (columns: {cols})")
        })
    }

    fn text_column(&self, name: &str) -> Result<Vec<String>, String> {
        let i = self.index(name)?;
        Ok(self.rows.iter().map(|r| r[i].clone()).collect())
    }

    /// A numeric column; empty or non-numeric cells are NaN (skipped when drawn).
    fn column(&self, name: &str) -> Result<Vec<f64>, String> {
        let i = self.index(name)?;
        Ok(self
            .rows
            .iter()
            .map(|r| r[i].trim().parse::<f64>().unwrap_or(f64::NAN))
            .collect())
    }
}

/// Fields of a CSV line; a quoted field may hold commas and doubled quotes.
fn split(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                chars.next();
                if let Some(f) = out.last_mut() {
                    f.push('"');
                }
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(String::new()),
            c => {
                if let Some(f) = out.last_mut() {
                    f.push(c);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_and_columns() {
        assert_eq!(split("a,\"b,c\",\"d\"\"e\""), vec!["a", "b,c", "d\"e"]);
        let t = Table::parse("t,x\n0,1\n1,\n").unwrap();
        assert_eq!(t.column("t").unwrap(), vec![0.0, 1.0]);
        assert!(t.column("x").unwrap()[1].is_nan());
        assert!(t.column("y").unwrap_err().contains("columns: t, x"));
        assert!(Table::parse("a,b\n1\n").is_err());
        let (xs, ys) = points(&[2.0, 1.0, f64::NAN], &[20.0, 10.0, 0.0], |_| true);
        assert_eq!((xs, ys), (vec![1.0, 2.0], vec![10.0, 20.0]));
    }
}
