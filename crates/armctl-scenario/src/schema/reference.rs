//! `[reference]`: `kind` picks a path — a hand (Cartesian) path, converted
//! by IK where the controller needs joints, or a joint path — next to the
//! keys every path shares (what the controller gets, holds, repeats, time
//! scaling, the IK seed).

use crate::tagged::{self, Kind, TaggedTable};
use serde::{Deserialize, Deserializer};

/// `[reference]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceSpec {
    /// The `kind` as written in the file.
    pub kind: String,
    /// The path and its own settings.
    pub path: PathSpec,
    /// What every path shares.
    pub shared: ReferenceShared,
}

/// What the controller is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Provide {
    /// What it reads (default); a hand path is always logged as the tip reference.
    #[default]
    Auto,
    /// The joint path (a hand path IK-converted).
    Joint,
    /// The hand path.
    Cartesian,
    /// Both.
    Both,
}

/// How long the end of the move is held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HoldSpec {
    /// This many seconds (`hold = 0.5`).
    Seconds(f64),
    /// As long as the move took (`hold = "as_long_as_move"`, the Koivo–Guo runs).
    AsLongAsMove,
}

impl<'de> Deserialize<'de> for HoldSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = HoldSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("seconds or \"as_long_as_move\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<HoldSpec, E> {
                Ok(HoldSpec::Seconds(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<HoldSpec, E> {
                Ok(HoldSpec::Seconds(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<HoldSpec, E> {
                Ok(HoldSpec::Seconds(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<HoldSpec, E> {
                match s {
                    "as_long_as_move" => Ok(HoldSpec::AsLongAsMove),
                    other => Err(E::unknown_variant(other, &["as_long_as_move"])),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// The keys of `[reference]` every path shares.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceShared {
    /// What the controller gets.
    #[serde(default)]
    pub provide: Provide,
    /// Hold at the end (default: no hold).
    #[serde(default)]
    pub hold: Option<HoldSpec>,
    /// Repeat the move this many times (hand paths). Default 1.
    #[serde(default)]
    pub repeats: Option<usize>,
    /// Each repeat goes out and comes back (hand paths).
    #[serde(default)]
    pub out_and_back: Option<bool>,
    /// Slow down (> 1) or speed up (< 1) a hand path's time law.
    #[serde(default)]
    pub time_scale: Option<f64>,
    /// Time-scale a hand path so its peak hand speed is this (m/s).
    #[serde(default)]
    pub peak_speed_m_s: Option<f64>,
    /// The configuration the IK of a hand path starts from. Default: the robot's mid-range.
    #[serde(default)]
    pub ik_seed: Option<Vec<f64>>,
}

impl TaggedTable for ReferenceSpec {
    const TABLE: &'static str = "reference";
    const SHARED_KEYS: &'static [&'static str] = &[
        "provide",
        "hold",
        "repeats",
        "out_and_back",
        "time_scale",
        "peak_speed_m_s",
        "ik_seed",
    ];
    const OPEN: bool = false;
    type Shared = ReferenceShared;
    type Variant = PathSpec;
    fn assemble(shared: ReferenceShared, name: String, kind: Kind<PathSpec>) -> Self {
        match kind {
            Kind::Builtin(path) => ReferenceSpec {
                kind: name,
                path,
                shared,
            },
            Kind::Custom { .. } => unreachable!("closed table"),
        }
    }
}

impl<'de> Deserialize<'de> for ReferenceSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        tagged::deserialize(d)
    }
}

/// The paths, by `kind`. The papers' paths come from `armctl_trajectory::paper`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum PathSpec {
    /// Koivo–Guo trajectory 1: the line P1 → P2 in 0.6 s, the hand turning 84°.
    KoivoGuoLine {},
    /// Koivo–Guo trajectory 2: the circle.
    KoivoGuoCircle {},
    /// Li–Han curve (17).
    LiHanCurve17 {
        /// Origin of the curve's frame in the base frame (m). Default: the
        /// base origin; the PUMA 560 runs put it at the shoulder
        /// (docs/papers.md, "Practical notes": the curve is centred on the
        /// base axis at shoulder height).
        #[serde(default)]
        origin_m: Option<[f64; 3]>,
        /// Revolutions (> 0, 20 s each as written). Default 1.
        #[serde(default)]
        revolutions: Option<f64>,
    },
    /// The Li–Han Fig. 3 smooth curve.
    LiHanSmoothCurve {
        /// Hand speed (m/s). Default 0.2 (Fig. 3).
        #[serde(default)]
        speed_m_s: Option<f64>,
    },
    /// One of the Li–Han lines (Fig. 4).
    LiHanLine {
        /// 0, 1 or 2 (the last through the singular origin). Default 0.
        #[serde(default)]
        index: usize,
        /// Hand speed (m/s; the paper's blends). Default: the paper's timing.
        #[serde(default)]
        speed_m_s: Option<f64>,
    },
    /// The Li–Han triangle (Fig. 5).
    LiHanTriangle {
        /// Hand speed (m/s; the paper's blends). Default: the paper's timing.
        #[serde(default)]
        speed_m_s: Option<f64>,
    },
    /// The Li–Han moving target (Fig. 6).
    LiHanMovingTarget {},
    /// A straight line.
    Line {
        /// Start (m).
        from_m: [f64; 3],
        /// End (m).
        to_m: [f64; 3],
        /// Move time (s): trapezoidal, a quarter of it blending at each end.
        #[serde(default)]
        duration_s: Option<f64>,
        /// Or the cruise speed (m/s), with `blend_s`.
        #[serde(default)]
        speed_m_s: Option<f64>,
        /// Acceleration/deceleration time (s) with `speed_m_s`.
        #[serde(default)]
        blend_s: Option<f64>,
    },
    /// Corner points joined by lines, stopping at each corner.
    Polyline {
        /// Corner points (m).
        points_m: Vec<[f64; 3]>,
        /// Cruise speed (m/s).
        speed_m_s: f64,
        /// Acceleration/deceleration time per segment (s).
        blend_s: f64,
    },
    /// A constant joint set-point (regulation).
    JointSetpoint {
        /// Target positions.
        q_target: Vec<f64>,
    },
    /// A rest-to-rest quintic in joint space.
    JointQuintic {
        /// Target positions.
        q_target: Vec<f64>,
        /// Start positions (default: `initial.q`, else zeros).
        #[serde(default)]
        q_start: Option<Vec<f64>>,
        /// Move time (s).
        duration_s: f64,
    },
    /// A periodic finite Fourier series per joint, the excitation of
    /// identification (`armctl_trajectory::FourierExcitation`):
    /// q_j(t) = q₀_j + Σ_l a_jl/(ω l) sin(ω l t) − b_jl/(ω l) cos(ω l t),
    /// ω = 2π `base_hz`; coefficients used as given.
    JointFourier {
        /// Base frequency (Hz): the period is 1/`base_hz`.
        base_hz: f64,
        /// Centre positions q₀.
        q_centre: Vec<f64>,
        /// a[j][l] (rad/s or m/s), harmonic l + 1, one row per joint.
        a: Vec<Vec<f64>>,
        /// b[j][l], same shape.
        b: Vec<Vec<f64>>,
        /// Length in periods.
        periods: f64,
    },
}
