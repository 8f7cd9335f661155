//! Two-parameter pictures of the dynamics: regime maps (a scenario over a plane of two keys,
//! each cell classified) and basins of attraction (a plane of initial conditions on the
//! Poincaré section, each cell labelled with the attractor it settles on).
//!
//! Both are grids ([`Grid`]) computed coarse to fine in parallel batches; a cell keeps a few
//! numbers ([`Cell`]), never a time history, so a million-cell map stays small. The
//! journal of the finished cells ([`crate::request::units::Journal`]) lets an interrupted map
//! resume where it stopped.

mod attractors;
mod basins;
mod cell;
mod cost;
pub(crate) mod driver;
mod entropy;
mod grid;
mod probe;
mod regime;
mod table;

pub use attractors::{Attractor, Basins, Label};
pub use basins::{
    BasinSink, BasinSpec, StateError, available, basin_probes, basins, basins_from_probes,
    basins_probed, basins_table, state_names,
};
pub use cell::{Cell, settle};
pub use cost::CellCost;
pub use entropy::{BasinEntropy, DEFAULT_BOX_CELLS, basin_entropy};
pub use grid::{Axis, Grid, GridError, MAX_AXIS_STEPS, MAX_CELLS, fnv1a};
pub use probe::{Probe, ProbeError};
pub use regime::{MapSpec, map};
pub use table::{RowError, Table};

/// Why a map stopped.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// A cell could not run (an invalid value, a bad state).
    #[error(transparent)]
    Run(#[from] crate::simulation::RunError),
    /// A basin picture put together from probes lacks a cell's.
    #[error("cell {0} has no probe")]
    MissingProbe(usize),
    /// Writing the finished cells failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

impl From<crate::scenario::ScenarioError> for MapError {
    fn from(e: crate::scenario::ScenarioError) -> Self {
        Self::Run(e.into())
    }
}
