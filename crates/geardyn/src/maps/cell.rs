//! One cell of a map: a run of the scenario through its stages ([`Staged`], the path of
//! `geardyn run`) that keeps a few numbers, never a time history.

use crate::analysis::{Classification, ContactRegime};
use crate::model::observables::{Dimension, Scales};
use crate::scenario::Scenario;
use crate::simulation::{RunError, Samples, Session, Staged};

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
    /// Whether the integration diverged.
    #[must_use]
    pub fn diverged(&self) -> bool {
        self.classification == Classification::Diverged
    }
}

/// A run settled through its stages.
#[derive(Debug, Clone)]
pub struct Settled {
    /// The numbers a map keeps.
    pub cell: Cell,
    /// The state part (coordinates, velocities) of each strobe of the record window.
    pub strobes: Vec<Vec<f64>>,
    /// End state and grid index, to continue from.
    pub end: (Vec<f64>, u64),
}

/// Runs `scenario` from its static equilibrium or from `start` (state, grid index) through
/// transient, record and Lyapunov stretch, keeping only the strobes of the record window.
///
/// # Errors
/// An invalid scenario or start state.
pub fn settle(scenario: &Scenario, start: Option<(&[f64], u64)>) -> Result<Settled, RunError> {
    let session = match start {
        None => Session::new(scenario)?,
        Some((state, index)) => Session::resume(scenario, state, index)?,
    };
    let delta = crate::simulation::observable_index(session.model(), "delta1")?;
    let coordinates = 2 * session.model().coordinates().len();
    let length = Scales::new(session.coefficients(), &scenario.params)
        .unit(Dimension::Length, scenario.run.units)
        .0;
    let mut staged = Staged::new(session);
    let mut strobes = Vec::new();
    let outcome = loop {
        if let Some(outcome) = staged.outcome() {
            break outcome.clone();
        }
        let chunk = staged.step(u64::MAX, Samples::OnlyRecord(u64::MAX));
        strobes.extend(
            chunk
                .strobes
                .into_iter()
                .map(|(_, _, row)| row[..coordinates].to_vec()),
        );
    };
    let session = staged.session();
    let dte = &outcome.stats.get(delta);
    let mut contact = [None; 2];
    for (slot, summary) in contact.iter_mut().zip(&outcome.contact) {
        *slot = Some(summary.regime);
    }
    Ok(Settled {
        cell: Cell {
            classification: outcome.classification,
            lyapunov: outcome.lyapunov_per_period(),
            contact,
            dte_rms: dte.map_or(f64::NAN, |s| s.rms_fluctuation() * length),
            dte_peak_to_peak: dte.map_or(f64::NAN, |s| s.peak_to_peak() * length),
        },
        strobes,
        end: (session.state(), session.index()),
    })
}
