//! geardyn: nonlinear dynamics of the gear transmission of an automated mechanical
//! transmission (two gear pairs on two shafts), after the paper in `docs/model.md`.
//!
//! The physics is a library with no UI: [`schema`] (how a parameter is declared),
//! [`model`] (equations), [`solver`] (integrators), [`analysis`] (pure functions over
//! trajectories and systems), [`simulation`] (a run: stages, cancel, progress, chunks),
//! [`sweep`], [`maps`] (regime maps and basins), [`orbits`] (periodic orbits, stability, continuation), [`scenario`] (keys, files, presets), [`export`] and [`files`], and [`worker`] (a
//! background thread). The command line ([`cli`]) and the window ([`ui`]) are thin clients.

pub mod analysis;
pub mod cli;
pub mod ensemble;
pub mod export;
pub mod files;
pub mod lessons;
pub mod maps;
pub mod model;
pub mod orbits;
pub mod scenario;
pub mod schema;
pub mod shard;
pub mod simulation;
pub mod solver;
pub mod sweep;
pub mod ui;
pub mod worker;
