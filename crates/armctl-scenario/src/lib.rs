//! Typed TOML scenarios for the armctl stack: one file describes the robot,
//! the simulated plant, the controller and its settings, the reference and
//! the run ([`schema`]); it is read with every error at its
//! `file:line:column` ([`load`]), checked and built into an `armctl-sim`
//! runner by a [`Builder`] (which also runs user controllers registered on
//! it), run into a log and a [`Summary`] ([`run()`]; or with the log
//! written to disk as it goes, in bounded memory: [`run_streamed`]), drawn ([`figures`]),
//! and many of them swept in parallel ([`sweep`]). `docs/scenarios.md`
//! documents every key.

mod build;
mod error;
pub mod figures;
pub mod identify;
mod load;
mod progress;
mod run;
pub mod schema;
mod stream;
pub mod sweep;
mod tagged;

pub use build::{
    build, robot_model, BoxedController, Builder, Built, ControllerContext, ControllerFactory, Part,
    ScenarioRunner,
};
pub use error::{error_chain, OverrideProblem, Problem, RegistrationProblem, ScenarioError, SyntaxCause};
pub use load::{line_col, load, load_str, load_with_overrides, parse_override, set_dotted, Loaded, Override};
pub use progress::{ProgressBar, RunProgress};
pub use run::{run, run_built, run_observed, Outcome, RunStatus, Summariser, Summary, WindowMetrics};
pub use schema::Scenario;
pub use stream::{csv_size, run_streamed, StreamOptions, Streamed};

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
