//! Regime maps: a scenario over a plane of two real keys, each cell run through its stages
//! and reduced to a [`Cell`], computed coarse to fine so a partial map is already a picture.

use crate::scenario::{Key, Scenario, ScenarioError};
use crate::simulation::{Monitor, RunError};
use crate::sweep::Start;

use crate::ensemble::{LANES, Settle, settle_batch};

use super::cell::{Cell, settle};
use super::driver::{self, Tracker};
use super::{Grid, MapError};

/// What a regime map varies.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// The plane: `grid.x.name` and `grid.y.name` are the keys' names.
    pub grid: Grid,
    /// Key along x.
    pub x: Key,
    /// Key along y.
    pub y: Key,
    /// Each cell from the static equilibrium (cells in parallel), or each cell of a row from
    /// its left neighbour's end state (rows in parallel), so hysteresis shows.
    pub start: Start,
}

impl MapSpec {
    /// The scenario of cell `index`.
    ///
    /// # Errors
    /// A value outside its key's range.
    pub fn scenario(&self, base: &Scenario, index: usize) -> Result<Scenario, ScenarioError> {
        let (x, y) = self.grid.values(index);
        base.with(&[
            (self.x, crate::schema::Value::Real(x)),
            (self.y, crate::schema::Value::Real(y)),
        ])
    }

    /// Checks that every corner of the plane is a valid scenario (the ranges are intervals,
    /// so every cell is).
    ///
    /// # Errors
    /// The first corner outside a key's range, named.
    pub fn check(&self, base: &Scenario) -> Result<(), ScenarioError> {
        let (nx, ny) = (self.grid.x.steps, self.grid.y.steps);
        for index in [0, nx - 1, (ny - 1) * nx, nx * ny - 1] {
            self.scenario(base, index)?;
        }
        Ok(())
    }
}

/// Computes the cells of the map of `base` for which `done` is false, coarse to fine, handing
/// batches of finished cells to `sink` (in no particular cell order across batches).
///
/// Returns `false` when the monitor cancelled.
///
/// # Errors
/// An invalid cell scenario, the sink's I/O error.
pub fn map(
    base: &Scenario,
    spec: &MapSpec,
    done: &dyn Fn(usize) -> bool,
    monitor: &dyn Monitor,
    sink: &mut dyn FnMut(Vec<(usize, Cell)>) -> std::io::Result<()>,
) -> Result<bool, MapError> {
    spec.check(base)?;
    let grid = &spec.grid;
    let left = (0..grid.len()).filter(|&c| !done(c)).count();
    let mut tracker = Tracker::new(monitor, grid.len() - left, grid.len());
    let lanes = |cells: &Vec<usize>| in_lanes(base, spec, cells, monitor);
    let levels = match spec.start {
        Start::Equilibrium => grid.coarse_to_fine(),
        Start::Continuation => grid.rows_coarse_to_fine(),
    };
    for level in levels {
        let finished = match spec.start {
            Start::Equilibrium => {
                let left: Vec<usize> = level.into_iter().filter(|&c| !done(c)).collect();
                let batches: Vec<Vec<usize>> = left.chunks(LANES).map(<[usize]>::to_vec).collect();
                driver::compute(&batches, LANES, lanes, &mut tracker, sink)?
            }
            // A row is walked whole or not at all: its cells depend on their neighbours.
            Start::Continuation => {
                let rows: Vec<usize> = level
                    .into_iter()
                    .filter(|&j| !done(j * grid.x.steps))
                    .collect();
                driver::compute(
                    &rows,
                    grid.x.steps,
                    |&j| row(base, spec, j, monitor),
                    &mut tracker,
                    sink,
                )?
            }
        };
        if !finished {
            return Ok(false);
        }
    }
    Ok(true)
}

/// Cells `cells` (at most [`LANES`]) of the map from the equilibrium, run in one ensemble.
pub(super) fn in_lanes(
    base: &Scenario,
    spec: &MapSpec,
    cells: &[usize],
    monitor: &dyn Monitor,
) -> Result<Vec<(usize, Cell)>, RunError> {
    let scenarios = cells
        .iter()
        .map(|&index| spec.scenario(base, index))
        .collect::<Result<Vec<_>, _>>()?;
    let settled = settle_batch(Settle {
        monitor,
        ..Settle::new(&scenarios)
    })?;
    Ok(cells
        .iter()
        .zip(settled.iter().zip(&scenarios))
        .map(|(&index, (s, scenario))| (index, Cell::of(&s.outcome, scenario)))
        .collect())
}

/// Row `j` walked along x, each cell from its left neighbour's end state (the first, and any
/// after a divergence, from the equilibrium); cut short when `monitor` cancels (the driver
/// then drops it).
pub(super) fn row(
    base: &Scenario,
    spec: &MapSpec,
    j: usize,
    monitor: &dyn Monitor,
) -> Result<Vec<(usize, Cell)>, RunError> {
    let nx = spec.grid.x.steps;
    let mut cells = Vec::with_capacity(nx);
    let mut state: Option<(Vec<f64>, u64)> = None;
    for index in j * nx..(j + 1) * nx {
        if monitor.cancelled() {
            break;
        }
        let scenario = spec.scenario(base, index)?;
        let start = state.as_ref().map(|(s, n)| (s.as_slice(), *n));
        let settled = settle(&scenario, start)?;
        let cell = Cell::of(&settled.outcome, &scenario);
        state = (!cell.diverged()).then_some(settled.end);
        cells.push((index, cell));
    }
    Ok(cells)
}
