//! The registration hook: a controller defined here, outside the workspace
//! crates, runs from a scenario file through `Builder::register_controller`
//! — with its own typed settings, the shared `[controller]` keys (period,
//! adapter) and every check of the built-in controllers.

use armctl_control::{
    Actuation, ControlError, Controller, ControllerInfo, Measurement, Reference, ReferenceKind,
};
use armctl_scenario::{
    error_chain, load_str, BoxedController, Builder, ControllerContext, RunStatus, ScenarioError,
};
use serde::Deserialize;
use std::path::Path;

/// The user's settings: a joint PD with one gain pair for every joint.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PdSettings {
    stiffness: f64,
    damping: f64,
}

/// The user's controller: τ = K (q_ref − q) + D (q̇_ref − q̇) + g(q), with
/// g from the model the scenario gives it.
struct UserPd {
    info: ControllerInfo,
    k: f64,
    d: f64,
    model: armctl_dynamics::Model,
    data: armctl_dynamics::Data,
}

impl Controller for UserPd {
    fn info(&self) -> &ControllerInfo {
        &self.info
    }
    fn reset(&mut self) {}
    fn step(&mut self, m: &Measurement, r: &Reference, command: &mut [f64]) -> Result<(), ControlError> {
        let r = r.joint.as_ref().ok_or(ControlError::MissingReference {
            needed: ReferenceKind::Joint,
        })?;
        let g = armctl_dynamics::gravity(&self.model, &mut self.data, m.q.as_slice())
            .map_err(|source| ControlError::Model { t: m.t, source })?;
        for j in 0..self.info.dof() {
            command[j] = self.k * (r.q[j] - m.q[j]) + self.d * (r.qd[j] - m.qd[j]) + g[j];
        }
        Ok(())
    }
}

fn factory(
    settings: &armctl_scenario::schema::CustomSettings,
    ctx: &ControllerContext<'_>,
) -> Result<BoxedController, Box<dyn std::error::Error + Send + Sync>> {
    let s: PdSettings = settings.parse()?;
    if !(s.stiffness > 0.0 && s.damping >= 0.0) {
        return Err(format!("gains must be positive, got {} and {}", s.stiffness, s.damping).into());
    }
    let info = ControllerInfo::new(
        "user_pd",
        ctx.model.nv(),
        ctx.period,
        ReferenceKind::Joint,
        Actuation::Torque,
    )?;
    Ok(Box::new(UserPd {
        info,
        k: s.stiffness,
        d: s.damping,
        model: ctx.model.clone(),
        data: ctx.model.data(),
    }))
}

const SCENARIO: &str = r#"
[robot]
model = "planar_2r"
[controller]
kind = "user_pd"
period_s = 0.005
stiffness = 60.0
damping = 12.0
[reference]
kind = "joint_quintic"
q_target = [0.5, -0.4]
duration_s = 1.0
hold = 1.0
"#;

fn builder() -> Builder {
    let mut b = Builder::new();
    b.register_controller("user_pd", factory).unwrap();
    b
}

#[test]
fn a_registered_controller_runs_from_a_scenario_file() {
    let loaded = load_str(SCENARIO, "user.toml", Path::new(".")).unwrap();
    let out = builder().run(&loaded).unwrap();
    assert_eq!(out.summary.status, RunStatus::Ok, "{:?}", out.summary.error);
    assert_eq!(out.summary.controller, "user_pd");
    assert_eq!(out.summary.samples, 401);
    // PD plus exact gravity compensation converges to a set-point (a
    // Lyapunov argument): after the 1 s hold the arm is at the target
    let last = &out.summary.all.final_error_per_joint;
    assert!(last.iter().all(|e| *e < 1e-2), "{last:?}");
    let (q, _) = armctl_scenario::figures::joint(&out.log, 0);
    assert!((q.last().unwrap() - 0.5).abs() < 1e-2, "{:?}", q.last());
}

#[test]
fn without_registration_the_kind_is_unknown() {
    let loaded = load_str(SCENARIO, "user.toml", Path::new(".")).unwrap();
    let e = armctl_scenario::build(&loaded).unwrap_err();
    assert!(
        matches!(&e, ScenarioError::UnknownController { kind, .. } if kind == "user_pd"),
        "{e}"
    );
    assert!(e.to_string().contains("li_han"), "{e}");
}

#[test]
fn the_users_settings_errors_keep_their_chain() {
    let text = SCENARIO.replace("damping = 12.0", "damping = 12.0\ndampnig = 1.0");
    let loaded = load_str(&text, "user.toml", Path::new(".")).unwrap();
    let e = builder().build(&loaded).unwrap_err();
    let chain = error_chain(&e);
    assert!(
        chain.starts_with("controller kind `user_pd`: unknown field `dampnig`"),
        "{chain}"
    );
    let text = SCENARIO.replace("stiffness = 60.0", "stiffness = -1.0");
    let e = builder()
        .build(&load_str(&text, "user.toml", Path::new(".")).unwrap())
        .unwrap_err();
    assert!(error_chain(&e).contains("gains must be positive"), "{e}");
}

#[test]
fn the_shared_keys_apply_to_a_registered_controller() {
    // its torque command drives a voltage plant through the inverse motor model
    let text = SCENARIO
        .replace("model = \"planar_2r\"", "model = \"puma560\"")
        .replace(
            "q_target = [0.5, -0.4]",
            "q_target = [0.2, -0.2, 0.2, 0.0, 0.0, 0.0]",
        )
        .replace(
            "period_s = 0.005",
            "period_s = 0.005\nadapter = \"torque_to_voltage\"",
        )
        .replace(
            "[reference]",
            "[plant.drive]\nkind = \"dc_motor\"\nmotors = \"puma560\"\n[reference]",
        );
    let loaded = load_str(&text, "user.toml", Path::new(".")).unwrap();
    let out = builder().run(&loaded).unwrap();
    assert_eq!(out.summary.status, RunStatus::Ok, "{:?}", out.summary.error);
    assert_eq!(out.summary.controller, "user_pd+motor");
}

#[test]
fn built_in_and_repeated_kinds_cannot_be_registered() {
    let mut b = builder();
    for (kind, problem) in [
        ("li_han", armctl_scenario::RegistrationProblem::BuiltIn),
        ("user_pd", armctl_scenario::RegistrationProblem::AlreadyRegistered),
        ("User PD", armctl_scenario::RegistrationProblem::BadName),
    ] {
        match b.register_controller(kind, factory) {
            Err(ScenarioError::Registration { reason, .. }) => assert_eq!(reason, problem, "{kind}"),
            other => panic!("{kind}: {other:?}"),
        }
    }
    assert_eq!(b.registered(), vec!["user_pd".to_string()]);
}
