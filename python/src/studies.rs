//! The studies for Python: a sweep, a continuation of periodic orbits, a regime map and a
//! basin picture, each as the command line runs it (the engine's requests, checked the same
//! way) and each returning its table (the numbers of the CLI's CSV) with its JSON summary.
//!
//! The request comes as JSON text of the engine's request (`geardyn::request`), which the
//! `geardyn` package makes from the keyword arguments.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::de::DeserializeOwned;

use geardyn::export;
use geardyn::maps::{self, Cell};
use geardyn::request::{BasinsRequest, ContinuationRequest, MapRequest, SweepRequest};
use geardyn::scenario::Scenario;

use crate::scenario::{self, input_error, internal_error};
use crate::{tables, watch};

/// The scenario of the call's arguments and its request, from the request's JSON text.
fn asked<T: DeserializeOwned>(
    preset: Option<&str>,
    params: Option<&str>,
    assignments: &[String],
    request_json: &str,
) -> PyResult<(Scenario, T)> {
    let scenario = scenario::of(preset, params, assignments)?;
    let request = serde_json::from_str(request_json).map_err(input_error)?;
    Ok((scenario, request))
}

/// The result dict: `table` (`(headers, columns)`), `scenario` (TOML), `summary` (JSON text
/// or None) and `shape` (`(ny, nx)` of a plane, or None).
fn result<'py>(
    py: Python<'py>,
    table: export::Table,
    scenario: String,
    summary: Option<&impl serde::Serialize>,
    shape: Option<(usize, usize)>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("table", tables::to_python(py, table)?)?;
    out.set_item("scenario", scenario)?;
    let summary = summary
        .map(|s| serde_json::to_string(s).map_err(internal_error))
        .transpose()?;
    out.set_item("summary", summary)?;
    out.set_item("shape", shape)?;
    Ok(out)
}

/// `geardyn sweep`: the value of the key, the direction, each Poincaré point of the
/// observable, the DTE, divergence; a row per point.
#[pyfunction]
#[pyo3(signature = (preset=None, params=None, assignments=Vec::new(), request_json="{}", progress=None))]
pub fn sweep<'py>(
    py: Python<'py>,
    preset: Option<&str>,
    params: Option<&str>,
    assignments: Vec<String>,
    request_json: &str,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (base, request): (_, SweepRequest) = asked(preset, params, &assignments, request_json)?;
    let (base, spec) = request.prepare(&base, false).map_err(input_error)?;
    let points = watch::long(py, progress.as_ref(), |monitor| {
        geardyn::sweep::sweep(&base, &spec, monitor)
    })?
    .map_err(input_error)?;
    let table = export::sweep_of(&base, spec.key, &points);
    result(py, table, base.to_toml(), None::<&()>, None)
}

/// `geardyn continue`: the branches' points (a row each) and the summary with every branch's
/// special points and their multipliers.
#[pyfunction]
#[pyo3(signature = (preset=None, params=None, assignments=Vec::new(), request_json="{}", progress=None))]
pub fn continue_orbits<'py>(
    py: Python<'py>,
    preset: Option<&str>,
    params: Option<&str>,
    assignments: Vec<String>,
    request_json: &str,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (scenario, request): (_, ContinuationRequest) =
        asked(preset, params, &assignments, request_json)?;
    let (base, spec, branches) = watch::long(py, progress.as_ref(), |monitor| {
        request.run(&scenario, monitor)
    })?
    .map_err(input_error)?;
    let table = export::branches_of(&base, spec.key, &branches);
    let summary = export::ContinuationSummary::of(&base, spec.key.name(), &branches);
    result(py, table, base.to_toml(), Some(&summary), None)
}

/// `geardyn map`: a row per cell, row by row (x fastest), and the summary.
#[pyfunction]
#[pyo3(signature = (preset=None, params=None, assignments=Vec::new(), request_json="{}", progress=None))]
pub fn map<'py>(
    py: Python<'py>,
    preset: Option<&str>,
    params: Option<&str>,
    assignments: Vec<String>,
    request_json: &str,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (scenario, request): (_, MapRequest) = asked(preset, params, &assignments, request_json)?;
    let (base, spec) = request.prepare(&scenario).map_err(input_error)?;
    let cells = watch::long(py, progress.as_ref(), |monitor| {
        let mut cells: Vec<Option<Cell>> = vec![None; spec.grid.len()];
        maps::map(&base, &spec, &|_| false, monitor, &mut |batch| {
            for (index, cell) in batch {
                cells[index] = Some(cell);
            }
            Ok(())
        })
        .map(|_| cells)
    })?
    .map_err(input_error)?;
    let table = maps::Table::of(&base, &spec.grid).columns(&cells);
    let summary = export::MapSummary::of(&base, &spec, &cells);
    let shape = (spec.grid.y.steps, spec.grid.x.steps);
    result(py, table, base.to_toml(), Some(&summary), Some(shape))
}

/// `geardyn basins`: a row per cell, row by row (x fastest), and the summary with the
/// attractors.
#[pyfunction]
#[pyo3(signature = (preset=None, params=None, assignments=Vec::new(), request_json="{}", progress=None))]
pub fn basins<'py>(
    py: Python<'py>,
    preset: Option<&str>,
    params: Option<&str>,
    assignments: Vec<String>,
    request_json: &str,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (scenario, request): (_, BasinsRequest) =
        asked(preset, params, &assignments, request_json)?;
    let (base, spec) = request.prepare(&scenario).map_err(input_error)?;
    let basins = watch::long(py, progress.as_ref(), |monitor| {
        maps::basins(&base, &spec, monitor, &mut |_, _| {})
    })?
    .map_err(input_error)?;
    let table = maps::basins_table(&spec.grid, &basins.labels, &basins.attractors);
    let summary = export::BasinsSummary::of(&base, &spec, &basins);
    let shape = (spec.grid.y.steps, spec.grid.x.steps);
    result(py, table, base.to_toml(), Some(&summary), Some(shape))
}
