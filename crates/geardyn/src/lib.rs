//! geardyn: nonlinear dynamics of the gear transmission of an automated mechanical
//! transmission (two gear pairs on two shafts), after the paper in `docs/model.md`.
//!
//! The engine, with no UI and no command-line parser: [`schema`] (how a parameter is
//! declared), [`model`] (equations), [`solver`] (integrators), [`analysis`] (pure functions
//! over trajectories and systems), [`simulation`] (a run: stages, cancel, progress, chunks),
//! [`ensemble`] (members in SIMD lanes), [`sweep`], [`maps`] (regime maps and basins),
//! [`orbits`] (periodic orbits, stability, continuation), [`scenario`] (keys, files,
//! presets), [`shard`] (studies split across machines), [`lessons`] (the lesson format),
//! [`gears`] (a gear pair's geometry and its mesh stiffness from ISO 6336-1),
//! [`export`] and [`files`], and [`request`]: every study as one typed request, the one way
//! every client (the command line, the window, the Python package) drives a study. The
//! `geardyn` program (its command line, and the window of the `geardyn-gui` crate) is a thin
//! client of it.
//!
//! What a client names most is at the root: a scenario and its keys, a run, a study's
//! request, plan and outcome, and the table of what it found.

pub mod analysis;
pub mod ensemble;
pub mod export;
pub mod files;
pub mod gearbox;
pub mod gears;
pub mod lessons;
pub mod maps;
pub mod model;
pub mod orbits;
pub mod request;
pub mod scenario;
pub mod schema;
pub mod shard;
pub mod simulation;
pub mod solver;
pub mod sweep;

pub use export::{Column, Table, Values};
pub use request::{
    Field, Listed, Outcome, Plan, Request, RequestError, Study, StudyError, StudyKind, Visit,
    Wording,
};
pub use scenario::{Key, Scenario, ScenarioError, preset};
pub use simulation::{Monitor, Quiet, RunError, RunReport, run};
