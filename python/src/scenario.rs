//! A scenario from Python's arguments, as the command line makes it: a preset, a TOML file or
//! text, then `KEY=VALUE` assignments (the `geardyn` package formats keyword arguments so);
//! errors as [`InputError`] with the CLI's message.

use std::path::Path;

use pyo3::PyErr;

use geardyn::scenario::{Scenario, preset};

use super::InputError;

/// The scenario of `preset` or `params` (a path to a TOML file, or TOML text; `paper-fig3`
/// when neither), with `assignments` applied.
///
/// # Errors
/// [`InputError`]: both a preset and params, an unknown preset, a file that does not read, a
/// bad key or value.
pub fn of(
    preset_name: Option<&str>,
    params: Option<&str>,
    assignments: &[String],
) -> Result<Scenario, PyErr> {
    let base = match (preset_name, params) {
        (Some(_), Some(_)) => {
            return Err(InputError::new_err(
                "give either preset or params, not both",
            ));
        }
        (Some(name), None) => preset(name),
        (None, Some(text)) if looks_like_a_path(text) => Scenario::from_file(Path::new(text)),
        (None, Some(text)) => Scenario::from_toml(text, "params"),
        (None, None) => preset("paper-fig3"),
    }
    .map_err(input_error)?;
    base.with_assignments(assignments).map_err(input_error)
}

/// Whether `params` names a file rather than holding TOML: one line without `=`.
fn looks_like_a_path(params: &str) -> bool {
    !params.contains('=') && !params.contains('\n')
}

/// Bad input, with its message.
pub fn input_error(e: impl std::fmt::Display) -> PyErr {
    InputError::new_err(e.to_string())
}

/// A failure that is not the caller's (a result that does not serialise).
pub fn internal_error(e: impl std::fmt::Display) -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err(format!("geardyn: internal error: {e}"))
}
