//! Tables for Python: an [`export::Table`] as `(headers, columns)`, each column a NumPy array
//! of the very numbers the CSV file of the same table holds (before they are written with 11
//! significant digits).

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use geardyn::export;

/// `table` as `(headers, [column, …])`.
///
/// # Errors
/// Python's, building the tuple.
pub fn to_python(py: Python<'_>, table: export::Table) -> PyResult<Bound<'_, PyTuple>> {
    let columns: Vec<Bound<'_, PyArray1<f64>>> = table
        .columns
        .into_iter()
        .map(|column| PyArray1::from_vec(py, column))
        .collect();
    PyTuple::new(
        py,
        [
            table.headers.into_pyobject(py)?.into_any(),
            columns.into_pyobject(py)?.into_any(),
        ],
    )
}
