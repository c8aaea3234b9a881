//! `[controller]`: `kind` picks the controller; its typed settings sit next
//! to the keys every kind shares (period, delay, adapter, model). A kind the
//! crate does not know is kept with its raw settings for a controller
//! registered on the [`crate::Builder`].

use super::PerJoint;
use crate::tagged::{self, Kind, TaggedTable};
use armctl_control::{
    BlockWeight, DegeneratePolicy, EpsilonPolicy, LiHanGain, MotorPreset, VelocityReference,
};
use serde::{Deserialize, Deserializer};

/// `[controller]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerSpec {
    /// Sample period T (s); a whole multiple of `plant.dt_s` (or see `sim.fractional_period`).
    pub period_s: f64,
    /// Computation delay (0 or 1 sample).
    pub delay_samples: u32,
    /// Between the controller's command and the plant's input.
    pub adapter: AdapterSpec,
    /// The model a model-based controller uses.
    pub model: ModelChoice,
    /// Reset the controller to its initial state at the start of every
    /// repeat after the first (`reference.repeats > 1`): the memory-free
    /// twin of a repeated run.
    pub reset_at_repeats: bool,
    /// The `kind` as written in the file.
    pub kind: String,
    /// The controller and its settings.
    pub law: ControllerLaw,
}

/// The keys of `[controller]` every kind shares.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerShared {
    /// Sample period T (s).
    pub period_s: f64,
    /// Computation delay (0 or 1 sample). Default 0.
    #[serde(default)]
    pub delay_samples: u32,
    /// Default `"none"`.
    #[serde(default)]
    pub adapter: AdapterSpec,
    /// Default `"nominal"`.
    #[serde(default)]
    pub model: ModelChoice,
    /// Default false.
    #[serde(default)]
    pub reset_at_repeats: bool,
}

impl TaggedTable for ControllerSpec {
    const TABLE: &'static str = "controller";
    const SHARED_KEYS: &'static [&'static str] = &[
        "period_s",
        "delay_samples",
        "adapter",
        "model",
        "reset_at_repeats",
    ];
    const OPEN: bool = true;
    type Shared = ControllerShared;
    type Variant = BuiltinController;
    fn assemble(s: ControllerShared, name: String, kind: Kind<BuiltinController>) -> Self {
        ControllerSpec {
            kind: name,
            period_s: s.period_s,
            delay_samples: s.delay_samples,
            adapter: s.adapter,
            model: s.model,
            reset_at_repeats: s.reset_at_repeats,
            law: match kind {
                Kind::Builtin(b) => ControllerLaw::Builtin(b),
                Kind::Custom { kind, settings } => ControllerLaw::Custom(CustomSettings { kind, settings }),
            },
        }
    }
}

impl<'de> Deserialize<'de> for ControllerSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        tagged::deserialize(d)
    }
}

/// A built-in controller, or a kind for a registered one.
#[derive(Debug, Clone, PartialEq)]
pub enum ControllerLaw {
    /// One of the crate's controllers.
    Builtin(BuiltinController),
    /// Any other kind: its raw settings, for a controller registered on the builder.
    Custom(CustomSettings),
}

/// The settings of a controller kind the crate does not know: what a
/// factory registered on the [`crate::Builder`] reads.
#[derive(Debug, Clone, PartialEq)]
pub struct CustomSettings {
    /// The `kind` in the file.
    pub kind: String,
    /// `[controller]` without `kind` and the shared keys.
    pub settings: toml::Table,
}

impl CustomSettings {
    /// The settings as the factory's own serde type (add
    /// `#[serde(deny_unknown_fields)]` to it to reject typos).
    pub fn parse<T: serde::de::DeserializeOwned>(&self) -> Result<T, toml::de::Error> {
        T::deserialize(toml::Value::Table(self.settings.clone()))
    }
}

/// The built-in controllers: one variant per `kind`, holding its settings.
/// Adding a controller is one variant here and one arm in the builder.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BuiltinController {
    /// Koivo–Guo decentralised SISO STC (22)–(24): `armctl_control::SisoStc`.
    KoivoGuoSiso(SisoStcSpec),
    /// Koivo–Guo block MIMO STC (25)–(30): `armctl_control::BlockStc`.
    KoivoGuoMimo(BlockStcSpec),
    /// Li–Han (14) / (18): `armctl_control::LiHanController`.
    LiHan(LiHanSpec),
    /// Joint PD: `armctl_control::JointPd`.
    JointPd(PdSpec),
    /// Joint PD plus the model's gravity.
    PdGravity(PdSpec),
    /// Computed torque: `armctl_control::ComputedTorque`.
    ComputedTorque(PdSpec),
    /// Resolved-rate motion control: `armctl_control::ResolvedRate`.
    Rmrc(RmrcSpec),
    /// Operational-space control: `armctl_control::OperationalSpace`.
    Osc(OscSpec),
    /// Slotine–Li adaptive control: `armctl_control::SlotineLi`.
    SlotineLi(SlotineLiSpec),
}

impl BuiltinController {
    /// Every built-in kind.
    pub fn kinds() -> &'static [&'static str] {
        tagged::variant_names::<BuiltinController>()
    }
}

/// Which model a model-based controller uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelChoice {
    /// The robot as named, without payload or `mass_scale` (default).
    #[default]
    Nominal,
    /// The plant's own (payload and perturbation included).
    True,
}

/// What sits between the controller's command and the plant's input.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AdapterSpec {
    /// Nothing: the controller's output kind is the plant's input kind.
    #[default]
    None,
    /// A torque law on a voltage plant through the inverse motor model of
    /// the plant's motors (`armctl_control::TorqueToVoltage`).
    TorqueToVoltage,
    /// A voltage law on a torque plant through a current-mode amplifier
    /// τ = G K_t u / R (`armctl_control::VoltageToTorque`):
    /// `adapter = { voltage_to_torque = "plant_motors" }`,
    /// `{ voltage_to_torque = { motors = "puma560" } }` or
    /// `{ voltage_to_torque = { torque_per_volt = [...] } }`.
    VoltageToTorque(Amplifier),
}

/// The amplifier model of the voltage-to-torque adapter.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Amplifier {
    /// The plant's motors (`plant.drive.motors`).
    PlantMotors,
    /// A motor preset's G K_t / R.
    Motors(MotorPreset),
    /// The gain directly, per joint (N m/V or N/V).
    TorquePerVolt(PerJoint),
}

/// The estimator guards of the Koivo–Guo controllers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GuardsChoice {
    /// `armctl_estimation::Guards::default()`: bounded covariance, reset on breakdown.
    Default,
    /// No guards (the paper).
    None,
}

/// The preset the Koivo–Guo settings start from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StcPreset {
    /// The project's safe settings (default): `SisoStcConfig::guarded`.
    #[default]
    Guarded,
    /// The paper as printed: `SisoStcConfig::paper_literal`.
    PaperLiteral,
}

/// `[controller.stc]`: the settings both Koivo–Guo controllers share; unset
/// keys come from `preset`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StcSpec {
    /// The preset.
    #[serde(default)]
    pub preset: StcPreset,
    /// Forgetting factor μ ∈ (0, 1] of (12).
    #[serde(default)]
    pub forgetting: Option<f64>,
    /// P(0) = this · I.
    #[serde(default)]
    pub initial_covariance: Option<f64>,
    /// Covariance guards.
    #[serde(default)]
    pub guards: Option<GuardsChoice>,
    /// Known sign of b⁰ per joint (+1 / −1).
    #[serde(default)]
    pub b0_sign: Option<PerJoint>,
    /// Floor on |b̂⁰| (0 = no projection).
    #[serde(default)]
    pub b0_floor: Option<f64>,
    /// Position-correction gain c (0.5 in the paper).
    #[serde(default)]
    pub position_gain: Option<f64>,
    /// Reading of the velocity reference.
    #[serde(default)]
    pub velocity_reference: Option<VelocityReference>,
    /// |u| ≤ this (V). Default: the plant's voltage limit.
    #[serde(default)]
    pub voltage_limit_v: Option<f64>,
    /// Regress on the applied (saturated) u.
    #[serde(default)]
    pub regress_on_applied: Option<bool>,
    /// What to do at 0/0.
    #[serde(default)]
    pub on_degenerate: Option<DegeneratePolicy>,
}

/// `kind = "koivo_guo_siso"`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SisoStcSpec {
    /// Shared Koivo–Guo settings.
    #[serde(default)]
    pub stc: StcSpec,
    /// θ̂(0) = [â², b̂⁰, b̂¹, ĥ].
    #[serde(default)]
    pub initial_estimate: Option<[f64; 4]>,
    /// ε of (23): `"b0_squared"` (paper), `"zero"`, `{ constant = ε }`.
    #[serde(default)]
    pub epsilon: Option<EpsilonPolicy>,
}

/// `kind = "koivo_guo_mimo"`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlockStcSpec {
    /// Shared Koivo–Guo settings.
    #[serde(default)]
    pub stc: StcSpec,
    /// Initial diagonal of Â₂.
    #[serde(default)]
    pub initial_a2: Option<f64>,
    /// Initial b̂⁰.
    #[serde(default)]
    pub initial_b0: Option<f64>,
    /// Joint groups (0-based). Default: the paper's `[[0,1,2],[3,4,5]]` on
    /// a 6-joint arm, one group of every joint otherwise.
    #[serde(default)]
    pub groups: Option<Vec<Vec<usize>>>,
    /// R of (29): `"per_joint_squared"` (default), `"group_frobenius_squared"`, `{ constant = r }`.
    #[serde(default)]
    pub weight: Option<BlockWeight>,
}

/// Where the Li–Han gravity term comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GravityChoice {
    /// G(q) of the controller's model (default).
    #[default]
    Model,
    /// No gravity term.
    None,
}

/// `kind = "li_han"`: Li–Han (14) with a constant or the nonlinear gain (18).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiHanSpec {
    /// `{ constant = β }` or `{ nonlinear = { k, c } }`. Default: (18), k = 300, c = 0.07.
    #[serde(default = "paper_gain")]
    pub gain: LiHanGain,
    /// K_d per joint (N m s/rad).
    pub joint_damping: PerJoint,
    /// Extra task-space damping (NOT in the paper). Default 0.
    #[serde(default)]
    pub task_damping: f64,
    /// Gravity compensation.
    #[serde(default)]
    pub gravity: GravityChoice,
}

fn paper_gain() -> LiHanGain {
    LiHanGain::PAPER_NONLINEAR
}

/// `kind = "joint_pd" | "pd_gravity" | "computed_torque"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdSpec {
    /// Position gains (N m/rad for PD; 1/s² for computed torque).
    pub kp: PerJoint,
    /// Velocity gains (N m s/rad for PD; 1/s for computed torque).
    pub kv: PerJoint,
}

/// `kind = "rmrc"`: resolved-rate motion control.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RmrcSpec {
    /// Task-space position gain (1/s).
    pub task_gain: f64,
    /// Damped-least-squares λ. Default 1e-3.
    #[serde(default = "rmrc_damping")]
    pub damping: f64,
    /// Joint velocity-servo gains.
    pub kp: PerJoint,
    /// Joint velocity-servo damping.
    pub kv: PerJoint,
    /// Add G(q). Default true.
    #[serde(default = "yes")]
    pub gravity: bool,
}

fn rmrc_damping() -> f64 {
    1e-3
}
fn yes() -> bool {
    true
}

/// `kind = "osc"`: operational-space control.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OscSpec {
    /// Task stiffness (1/s²).
    pub kp: f64,
    /// Task damping (1/s).
    pub kv: f64,
    /// λ² added before inverting Λ⁻¹. Default 1e-6.
    #[serde(default = "osc_damping")]
    pub damping: f64,
    /// Null-space damping. Default 0.
    #[serde(default)]
    pub null_damping: f64,
}

fn osc_damping() -> f64 {
    1e-6
}

/// `kind = "slotine_li"`: τ = Y(q, q̇, q̇_r, q̈_r) θ̂ − K_D s, θ̂̇ = −Γ Yᵀ s.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlotineLiSpec {
    /// Λ (1/s): s = ė + Λ e.
    pub lambda: PerJoint,
    /// K_D (N m s/rad); or give `kd_bandwidth`.
    #[serde(default)]
    pub kd: Option<PerJoint>,
    /// K_D_j = this × M_jj(q = 0) of the controller's model (1/s): the same
    /// bandwidth on heavy and light joints.
    #[serde(default)]
    pub kd_bandwidth: Option<f64>,
    /// The rate of `armctl_control::relative_gamma` (1/s per unit relative
    /// error): every parameter adapts at the same relative rate; 0 turns
    /// adaptation off.
    pub adaptation_rate: f64,
    /// θ̂(0) from the controller's model with every mass and inertia × this
    /// (`Model::scale_masses`). Default 1.
    #[serde(default)]
    pub initial_mass_scale: Option<f64>,
    /// Adapt an armature column per joint. Default false.
    #[serde(default)]
    pub armature: bool,
    /// Adapt a viscous-friction column per joint. Default false.
    #[serde(default)]
    pub viscous: bool,
    /// Adapt a Coulomb-friction column per joint. Default false.
    #[serde(default)]
    pub coulomb: bool,
    /// Composite adaptation (Slotine & Li 1989): adds the prediction error
    /// of the filtered-torque regression. Absent: the plain law.
    #[serde(default)]
    pub composite: Option<CompositeSpec>,
}

/// `[controller.composite]` of `slotine_li`: θ̂̇ = −Γ (Yᵀ s + κ Wᵀ e),
/// `armctl_control::CompositeConfig`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompositeSpec {
    /// a (rad/s, > 0): the bandwidth of the torque filter a/(p + a).
    pub filter_bandwidth: f64,
    /// κ (≥ 0): the weight of the prediction error.
    pub kappa: f64,
}
