//! Tables for Python: an [`export::Table`] as `(headers, columns)`, each column a NumPy array
//! of the very values the CSV file of the same table holds (before its numbers are written
//! with 11 significant digits): `float64` (NaN where a row has no value), `int64`, `bool`, or
//! for words a list of `str` (the package makes it an array of strings).

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use geardyn::export::{self, Column};

/// `table` as `(headers, [column, …])`.
///
/// # Errors
/// Python's, building the tuple.
pub fn to_python(py: Python<'_>, table: export::Table) -> PyResult<Bound<'_, PyTuple>> {
    let columns = table
        .columns
        .into_iter()
        .map(|column| column_to_python(py, column))
        .collect::<PyResult<Vec<_>>>()?;
    PyTuple::new(
        py,
        [
            table.headers.into_pyobject(py)?.into_any(),
            columns.into_pyobject(py)?.into_any(),
        ],
    )
}

/// One column as a NumPy array (words: a list of `str`).
fn column_to_python(py: Python<'_>, column: Column) -> PyResult<Bound<'_, PyAny>> {
    Ok(match column {
        Column::Numbers(v) => PyArray1::from_vec(py, v).into_any(),
        Column::Gaps(v) => {
            PyArray1::from_iter(py, v.into_iter().map(|x| x.unwrap_or(f64::NAN))).into_any()
        }
        Column::Integers(v) => PyArray1::from_vec(py, v).into_any(),
        Column::Flags(v) => PyArray1::from_vec(py, v).into_any(),
        Column::Words(v) => v.into_pyobject(py)?.into_any(),
    })
}
