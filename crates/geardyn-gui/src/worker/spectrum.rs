//! A live run's whole Lyapunov spectrum (docs/model.md (L1)), when its scenario asks for it
//! (`lyapunov_spectrum`): computed on a helper thread from where the run ended its analysis,
//! as `geardyn run` computes it, while the run streams on; a new start cancels it.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use geardyn::export::SpectrumSummary;
use geardyn::scenario::Scenario;
use geardyn::simulation::Session;

use super::events::{Event, Outbox, panic_message};

/// Computes the spectrum of run `run` of `generation` from `(state, index)` of `scenario` on
/// a helper thread, reporting [`Event::Spectrum`] unless `cancel` is raised first.
pub(super) fn spawn(
    outbox: &Outbox,
    cancel: Arc<AtomicBool>,
    (generation, run): (u64, usize),
    scenario: &Scenario,
    (state, index): (Vec<f64>, u64),
) {
    let thread_outbox = outbox.clone();
    let scenario = scenario.clone();
    let spawned = std::thread::Builder::new()
        .name("geardyn-spectrum".into())
        .spawn(move || {
            let outbox = thread_outbox;
            let cancelled = || cancel.load(Ordering::Relaxed);
            let result = catch_unwind(AssertUnwindSafe(|| {
                let session =
                    Session::resume(&scenario, &state, index).map_err(|e| e.to_string())?;
                let spectrum = session
                    .lyapunov_spectrum(&cancelled)
                    .map_err(|e| e.to_string())?;
                let strobe = session.strobe_steps(scenario.run.strobe) as f64 * session.step_size();
                Ok(SpectrumSummary::new(
                    &spectrum,
                    session.jacobian_trace(),
                    strobe,
                ))
            }))
            .unwrap_or_else(|payload| {
                Err(format!(
                    "the spectrum panicked: {}",
                    panic_message(payload.as_ref())
                ))
            });
            if !cancelled() {
                outbox.send(Event::Spectrum {
                    generation,
                    run,
                    spectrum: result,
                });
            }
        });
    if let Err(e) = spawned {
        outbox.send(Event::Spectrum {
            generation,
            run,
            spectrum: Err(format!("cannot start the spectrum thread: {e}")),
        });
    }
}
