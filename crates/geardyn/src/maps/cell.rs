//! One cell of a map: a run of the scenario through its stages (the path of `geardyn run`,
//! [`crate::simulation::Staged`]) that keeps a few numbers, never a time history.

use crate::analysis::{Classification, ContactRegime};
use crate::model::observables::Scales;
use crate::scenario::Scenario;
use crate::simulation::{Outcome, Plan, RunError, Session, Settled, Staged};

/// What a map keeps of one cell (about 64 bytes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The response over the record window.
    pub classification: Classification,
    /// λ and its standard error per strobe period, when computed.
    pub lyapunov: Option<(f64, f64)>,
    /// Contact regime of mesh 1 and (coupled model) mesh 2.
    pub contact: [Option<ContactRegime>; 2],
    /// RMS of δ1's fluctuation over the record window, in the scenario's units (b_c or µm).
    pub dte_rms: f64,
    /// Peak-to-peak of δ1 over the record window, in the same units.
    pub dte_peak_to_peak: f64,
}

impl Cell {
    /// The cell of a run of `scenario` that found `outcome`.
    #[must_use]
    pub fn of(outcome: &Outcome, scenario: &Scenario) -> Self {
        let length = Scales::length(scenario.params.reference_length, scenario.run.units).0;
        let mut contact = [None; 2];
        for (slot, summary) in contact.iter_mut().zip(&outcome.contact) {
            *slot = Some(summary.regime);
        }
        Self {
            classification: outcome.classification,
            lyapunov: outcome.lyapunov_per_period(),
            contact,
            dte_rms: outcome.dte.rms_fluctuation() * length,
            dte_peak_to_peak: outcome.dte.peak_to_peak() * length,
        }
    }

    /// Whether the integration diverged.
    #[must_use]
    pub fn diverged(&self) -> bool {
        self.classification == Classification::Diverged
    }
}

/// Runs `scenario` from its static equilibrium or from `start` (state, grid index) through
/// transient, record and Lyapunov stretch on the scalar path, keeping only the strobes of the
/// record window.
///
/// # Errors
/// An invalid scenario or start state.
pub fn settle(scenario: &Scenario, start: Option<(&[f64], u64)>) -> Result<Settled, RunError> {
    let session = match start {
        None => Session::new(scenario)?,
        Some((state, index)) => Session::resume(scenario, state, index)?,
    };
    let plan = Plan {
        amplitudes: false,
        ..Plan::of(session.coefficients(), session.settings())
    };
    Ok(Staged::with_plan(session, plan).settle_session())
}
