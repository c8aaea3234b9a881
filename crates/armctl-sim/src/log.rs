//! The run log: one row per controller sample, columns fixed at the start
//! of the run, stored flat and preallocated so recording allocates nothing.
//!
//! Columns (joint `i` = 0..n, parameter `p` from `Controller::parameter_names`):
//! `t`, `q_i`, `qd_i` (true), `qm_i`, `qdm_i` (measured), `qref_i`, `qdref_i`
//! (joint reference; the true start when there is none), `tip_x/y/z`,
//! `tip_qw/qx/qy/qz` (tip orientation quaternion), `tipref_x/y/z` and
//! `tipref_qw/qx/qy/qz` (the Cartesian reference — orientation NaN when it
//! prescribes none — or the forward kinematics of the joint reference),
//! `u_i` (command as computed), `ua_i` (after saturation), `tau_i` (joint
//! torque the drives deliver at the sample), `energy` (mechanical, J), then
//! `p_<name>` per controller parameter.

use std::io::Write;

/// Column offsets of a log with `n` joints and `p` parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Joint count.
    pub n: usize,
    /// Parameter count.
    pub p: usize,
}

impl Layout {
    /// Time column.
    pub const T: usize = 0;
    /// First true position column.
    pub fn q(&self) -> usize {
        1
    }
    /// First true velocity column.
    pub fn qd(&self) -> usize {
        1 + self.n
    }
    /// First measured position column.
    pub fn qm(&self) -> usize {
        1 + 2 * self.n
    }
    /// First measured velocity column.
    pub fn qdm(&self) -> usize {
        1 + 3 * self.n
    }
    /// First joint reference position column.
    pub fn qref(&self) -> usize {
        1 + 4 * self.n
    }
    /// First joint reference velocity column.
    pub fn qdref(&self) -> usize {
        1 + 5 * self.n
    }
    /// Tip position x column (then y, z, then quaternion w, x, y, z).
    pub fn tip(&self) -> usize {
        1 + 6 * self.n
    }
    /// Tip reference position x column (then y, z).
    pub fn tipref(&self) -> usize {
        8 + 6 * self.n
    }
    /// Tip reference orientation quaternion w column (then x, y, z; NaN when
    /// the reference prescribes none).
    pub fn tipref_rot(&self) -> usize {
        11 + 6 * self.n
    }
    /// First command column.
    pub fn u(&self) -> usize {
        15 + 6 * self.n
    }
    /// First applied (saturated) command column.
    pub fn ua(&self) -> usize {
        15 + 7 * self.n
    }
    /// First joint torque column.
    pub fn tau(&self) -> usize {
        15 + 8 * self.n
    }
    /// Energy column.
    pub fn energy(&self) -> usize {
        15 + 9 * self.n
    }
    /// First parameter column.
    pub fn params(&self) -> usize {
        16 + 9 * self.n
    }
    /// Number of columns.
    pub fn width(&self) -> usize {
        16 + 9 * self.n + self.p
    }
}

/// Log of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    /// Column names, in order.
    pub columns: Vec<String>,
    /// Column layout.
    pub layout: Layout,
    /// Joint names.
    pub joint_names: Vec<String>,
    /// True for prismatic joints (errors in m, else rad).
    pub prismatic: Vec<bool>,
    /// Controller name.
    pub controller: String,
    /// Controller period T (s).
    pub period: f64,
    /// Whether a Cartesian reference was given (else `tipref` is FK of the joint reference).
    pub cartesian_reference: bool,
    /// Whether a joint reference was given.
    pub joint_reference: bool,
    data: Vec<f64>,
}

impl Log {
    /// An empty log with room for `capacity` rows.
    pub fn new(
        joint_names: Vec<String>,
        prismatic: Vec<bool>,
        parameter_names: &[String],
        controller: String,
        period: f64,
        capacity: usize,
    ) -> Self {
        let n = joint_names.len();
        let layout = Layout {
            n,
            p: parameter_names.len(),
        };
        let mut columns = vec!["t".to_string()];
        for prefix in ["q", "qd", "qm", "qdm", "qref", "qdref"] {
            for i in 0..n {
                columns.push(format!("{prefix}_{i}"));
            }
        }
        for c in ["tip_x", "tip_y", "tip_z", "tip_qw", "tip_qx", "tip_qy", "tip_qz"] {
            columns.push(c.into());
        }
        for c in [
            "tipref_x",
            "tipref_y",
            "tipref_z",
            "tipref_qw",
            "tipref_qx",
            "tipref_qy",
            "tipref_qz",
        ] {
            columns.push(c.into());
        }
        for prefix in ["u", "ua", "tau"] {
            for i in 0..n {
                columns.push(format!("{prefix}_{i}"));
            }
        }
        columns.push("energy".into());
        for p in parameter_names {
            columns.push(format!("p_{p}"));
        }
        debug_assert_eq!(columns.len(), layout.width());
        Log {
            columns,
            layout,
            joint_names,
            prismatic,
            controller,
            period,
            cartesian_reference: false,
            joint_reference: false,
            data: Vec::with_capacity(capacity * layout.width()),
        }
    }

    /// Appends a row (must be `layout.width()` long); allocation-free while within capacity.
    pub fn push_row(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.layout.width());
        self.data.extend_from_slice(row);
    }
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len() / self.layout.width()
    }
    /// True if no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Row `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        let w = self.layout.width();
        &self.data[k * w..(k + 1) * w]
    }
    /// Iterator over rows.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.data.chunks_exact(self.layout.width())
    }
    /// One column as a vector (for plots).
    pub fn column(&self, c: usize) -> Vec<f64> {
        self.rows().map(|r| r[c]).collect()
    }
    /// Index of the column named `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
    /// Time column.
    pub fn times(&self) -> Vec<f64> {
        self.column(Layout::T)
    }
    /// Names of the controller parameters logged.
    pub fn parameter_names(&self) -> Vec<&str> {
        self.columns[self.layout.params()..]
            .iter()
            .map(|c| c.strip_prefix("p_").unwrap_or(c))
            .collect()
    }

    /// Writes CSV (header, then one line per row; shortest round-trip
    /// decimal for each value, so the bytes depend only on the values).
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        writeln!(w, "{}", self.columns.join(","))?;
        for r in self.rows() {
            Log::write_csv_row(&mut w, r)?;
        }
        Ok(())
    }

    /// Writes one row as [`Log::write_csv`] does (for a log written as the
    /// run goes, e.g. `armctl_scenario::run_streamed`).
    pub fn write_csv_row<W: Write>(mut w: W, row: &[f64]) -> std::io::Result<()> {
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                w.write_all(b",")?;
            }
            write!(w, "{v}")?;
        }
        w.write_all(b"\n")
    }

    /// CSV into a string.
    pub fn to_csv(&self) -> String {
        let mut buf = Vec::new();
        self.write_csv(&mut buf).expect("writing to memory cannot fail");
        String::from_utf8(buf).expect("CSV is ASCII")
    }
}
