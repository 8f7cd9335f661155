//! A map's cost measured on a helper thread ([`CellCost::of_map`], [`CellCost::of_basins`]),
//! once per shape of run: the panel asks again only when something that changes a cell's cost
//! per mesh period changes (the model, the integrator, the steps per period, the kind of map,
//! its start, its axes), not when a slider moves a value.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Arc, OnceLock};

use geardyn::maps::CellCost;
use geardyn::scenario::{Integrator, Scenario};
use geardyn::sweep::Start;

use super::{MapStudy, panic_message};

/// What a cell's cost per mesh period depends on.
#[derive(Debug, Clone, PartialEq)]
struct Shape {
    coupled: bool,
    integrator: Integrator,
    steps_per_period: u32,
    /// A regime map's start and axes (`None` for basins).
    plane: Option<(Start, String, String)>,
}

impl Shape {
    fn of(scenario: &Scenario, study: &MapStudy) -> Self {
        Self {
            coupled: scenario.params.coupled,
            integrator: scenario.run.integrator,
            steps_per_period: scenario.run.steps_per_period,
            plane: match study {
                MapStudy::Regime(spec) => Some((
                    spec.start,
                    spec.grid.x.name.clone(),
                    spec.grid.y.name.clone(),
                )),
                MapStudy::Basins(_) => None,
            },
        }
    }
}

/// What a cell of `study` over `scenario` costs, measured on the calling thread (about a
/// tenth of a second).
///
/// # Errors
/// A cell that cannot run, in words.
pub fn measure(scenario: &Scenario, study: &MapStudy) -> Result<CellCost, String> {
    match study {
        MapStudy::Regime(spec) => CellCost::of_map(scenario, spec),
        MapStudy::Basins(_) => CellCost::of_basins(scenario),
    }
    .map_err(|e| e.to_string())
}

/// One measurement, under way or done.
pub struct CostProbe {
    shape: Shape,
    result: Arc<OnceLock<Result<CellCost, String>>>,
}

impl CostProbe {
    /// Starts measuring `study` over `scenario` on a helper thread; `wake` is called when
    /// done.
    #[must_use]
    pub fn start(scenario: &Scenario, study: &MapStudy, wake: impl Fn() + Send + 'static) -> Self {
        let result = Arc::new(OnceLock::new());
        let shape = Shape::of(scenario, study);
        let (filled, base, study) = (Arc::clone(&result), scenario.clone(), study.clone());
        let spawned = std::thread::Builder::new()
            .name("geardyn-map-cost".into())
            .spawn(move || {
                let measured = catch_unwind(AssertUnwindSafe(|| measure(&base, &study)));
                let _ = filled.set(match measured {
                    Ok(measured) => measured,
                    Err(payload) => Err(format!(
                        "measuring panicked: {}",
                        panic_message(payload.as_ref())
                    )),
                });
                wake();
            });
        if let Err(e) = spawned {
            let _ = result.set(Err(format!("cannot start the measuring thread: {e}")));
        }
        Self { shape, result }
    }

    /// Whether this measures what `study` over `scenario` would cost.
    #[must_use]
    pub fn fits(&self, scenario: &Scenario, study: &MapStudy) -> bool {
        self.shape == Shape::of(scenario, study)
    }

    /// The cost, once measured (`None` while under way).
    #[must_use]
    pub fn cost(&self) -> Option<&Result<CellCost, String>> {
        self.result.get()
    }
}
