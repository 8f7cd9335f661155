//! What the next map computes (the engine's requests: a regime map's, a basin picture's) and
//! how the panel colours it; whether its cells compute λ, from what a cell costs here; the
//! menu of its plane and its cells' stages.

use egui::Ui;
use serde::{Deserialize, Serialize};

use crate::widgets::choice_combo;
use crate::worker::cost::Picture;
use geardyn::maps::{self, CellCost};
use geardyn::request::{
    AxisName, BasinsRequest, CellLengths, MapRequest, Plane, Request, RequestError, Study,
};
use geardyn_figure::Colouring;

use geardyn::scenario::{Key, PlaneAxis, Scenario};
use geardyn::schema::Shape;
use geardyn::sweep::Start;

geardyn::choice! {
    /// What the map panel computes.
    pub enum MapKind {
        /// A plane of two scenario keys.
        #[default]
        Regime = "regime" / "regime map",
        /// A plane of initial conditions.
        Basins = "basins" / "basins of attraction",
    }
}

geardyn::choice! {
    /// When each cell of a map also computes its Lyapunov exponent (λ tells chaos from
    /// quasi-periodic motion where a cell is not periodic; it costs several plain periods).
    pub enum LyapunovWhen {
        /// Where the map with λ is measured to take at most [`AUTO_LYAPUNOV_SECONDS`].
        #[default]
        Auto = "auto" / "λ: auto (if under a minute)",
        /// In every map.
        Always = "always" / "λ: always",
        /// In no map: a cell that is not periodic cannot be told chaotic.
        Never = "never" / "λ: never",
    }
}

/// Longest map, in seconds on this machine, for which [`LyapunovWhen::Auto`] computes λ.
pub const AUTO_LYAPUNOV_SECONDS: f64 = 60.0;

/// Most values per axis in the window (a 400 × 400 map is 160 000 runs).
pub const MAX_STEPS: usize = 400;

/// What the next map computes and how the panel colours it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MapSettings {
    /// Regime map or basins.
    pub kind: MapKind,
    /// The next regime map (its cells' λ stretch as [`Self::lyapunov_when`] decides).
    pub regime: MapRequest,
    /// The next basin picture.
    pub basins: BasinsRequest,
    /// When a cell computes λ.
    pub lyapunov_when: LyapunovWhen,
    /// Mesh periods of the Lyapunov stretch per cell, when it computes λ.
    pub lyapunov_periods: u64,
    /// Regime map: what the colours show.
    pub colouring: Colouring,
    /// Regime map: draw the curves of special points over it.
    pub show_curves: bool,
}

/// A plane of `x` from … to in `steps` values and `y` so.
fn plane<A: AxisName>(x: (A, f64, f64, usize), y: (A, f64, f64, usize)) -> Plane<A> {
    Plane {
        x: Some(x.0),
        x_from: Some(x.1),
        x_to: Some(x.2),
        x_steps: x.3,
        y: Some(y.0),
        y_from: Some(y.1),
        y_to: Some(y.2),
        y_steps: y.3,
    }
}

impl Default for MapSettings {
    fn default() -> Self {
        let lengths = CellLengths {
            transient: Some(300),
            record: Some(64),
            lyapunov: 0,
        };
        Self {
            kind: MapKind::Regime,
            regime: MapRequest {
                plane: plane(
                    (Key::SPEED, 0.5, 0.75, 40),
                    (Key::INPUT_TORQUE, 10.0, 80.0, 30),
                ),
                lengths: lengths.clone(),
                start: Start::Equilibrium,
            },
            basins: BasinsRequest {
                plane: plane(
                    ("z1".to_string(), -10.0, 10.0, 40),
                    ("z1_dot".to_string(), -10.0, 10.0, 40),
                ),
                lengths,
                entropy_box: None,
            },
            lyapunov_when: LyapunovWhen::Auto,
            lyapunov_periods: 300,
            colouring: Colouring::Period,
            show_curves: true,
        }
    }
}

impl MapSettings {
    /// The stage lengths of the next map's cells.
    #[must_use]
    pub fn lengths(&self) -> &CellLengths {
        match self.kind {
            MapKind::Regime => &self.regime.lengths,
            MapKind::Basins => &self.basins.lengths,
        }
    }

    /// The stage lengths of the next map's cells, to change.
    pub fn lengths_mut(&mut self) -> &mut CellLengths {
        match self.kind {
            MapKind::Regime => &mut self.regime.lengths,
            MapKind::Basins => &mut self.basins.lengths,
        }
    }

    /// The stage lengths of a cell with the λ stretch on or off.
    fn lengths_with(&self, lyapunov: bool) -> CellLengths {
        CellLengths {
            lyapunov: if lyapunov { self.lyapunov_periods } else { 0 },
            ..self.lengths().clone()
        }
    }

    /// The names of the next map's axes.
    #[must_use]
    pub fn axis_names(&self) -> (String, String) {
        let names = |x: Option<&str>, y: Option<&str>| {
            (x.unwrap_or("?").to_string(), y.unwrap_or("?").to_string())
        };
        match self.kind {
            MapKind::Regime => {
                let p = &self.regime.plane;
                names(p.x.map(Key::name), p.y.map(Key::name))
            }
            MapKind::Basins => {
                let p = &self.basins.plane;
                names(p.x.as_deref(), p.y.as_deref())
            }
        }
    }

    /// The number of cells of the next map.
    #[must_use]
    pub fn cells(&self) -> usize {
        let (nx, ny) = match self.kind {
            MapKind::Regime => (self.regime.plane.x_steps, self.regime.plane.y_steps),
            MapKind::Basins => (self.basins.plane.x_steps, self.basins.plane.y_steps),
        };
        nx * ny
    }

    /// The next regime map's request, its cells' λ stretch on or off.
    fn regime_request(&self, lyapunov: bool) -> MapRequest {
        MapRequest {
            lengths: self.lengths_with(lyapunov),
            ..self.regime.clone()
        }
    }

    /// The next basin picture's request, its cells' λ stretch on or off.
    fn basins_request(&self, lyapunov: bool) -> BasinsRequest {
        BasinsRequest {
            lengths: self.lengths_with(lyapunov),
            ..self.basins.clone()
        }
    }

    /// The next map's request, its cells' λ stretch on or off.
    #[must_use]
    pub fn request(&self, lyapunov: bool) -> Request {
        match self.kind {
            MapKind::Regime => self.regime_request(lyapunov).into(),
            MapKind::Basins => self.basins_request(lyapunov).into(),
        }
    }

    /// The next map without λ, planned over `scenario`: what its cost is measured on.
    ///
    /// # Errors
    /// A request that does not fit the scenario.
    pub fn picture(&self, scenario: &Scenario) -> Result<Picture, RequestError> {
        Ok(match self.kind {
            MapKind::Regime => Picture::Map(self.regime_request(false).plan(scenario)?),
            MapKind::Basins => Picture::Basins(self.basins_request(false).plan(scenario)?),
        })
    }

    /// The next map's request over `scenario`, λ decided by a cost measured here and now
    /// where it needs one (a scripted start: the screenshot mode).
    ///
    /// # Errors
    /// A request that does not fit the scenario.
    pub fn request_measured(&self, scenario: &Scenario) -> Result<Request, RequestError> {
        let picture = self.picture(scenario)?;
        let cost = match self.lyapunov_when {
            LyapunovWhen::Auto => crate::worker::cost::measure(&picture).ok(),
            LyapunovWhen::Always | LyapunovWhen::Never => None,
        };
        Ok(self.request(self.lyapunov_plan(scenario, cost.as_ref()).on))
    }

    /// Whether the next map over `scenario` computes λ, and what it would take without and
    /// with it (seconds on this machine's threads) once `cost` is measured.
    #[must_use]
    pub fn lyapunov_plan(&self, scenario: &Scenario, cost: Option<&CellCost>) -> LyapunovPlan {
        let cells = self.cells();
        let seconds = cost.and_then(|cost| {
            let time = |lyapunov| {
                let run = self.lengths_with(lyapunov).apply(scenario).ok()?.run;
                Some(cost.seconds(cells, &run))
            };
            Some((time(false)?, time(true)?))
        });
        let on = match self.lyapunov_when {
            LyapunovWhen::Always => true,
            LyapunovWhen::Never => false,
            LyapunovWhen::Auto => seconds.is_some_and(|(_, with)| with <= AUTO_LYAPUNOV_SECONDS),
        };
        LyapunovPlan { on, seconds }
    }

    /// Takes the plane a scenario carries (`plane_x`, …), if it has one: a regime map's when
    /// its names are keys, the basins' when they are state coordinates; the numbers of values
    /// stay the panel's.
    pub fn adopt(&mut self, scenario: &Scenario) {
        let run = &scenario.run;
        let (Some(x_from), Some(x_to), Some(y_from), Some(y_to)) = (
            run.plane_x_from,
            run.plane_x_to,
            run.plane_y_from,
            run.plane_y_to,
        ) else {
            return;
        };
        let ends = (x_from, x_to, y_from, y_to);
        // The scenario checked its plane whole: two keys or two of its state coordinates.
        match (run.plane_x, run.plane_y) {
            (Some(PlaneAxis::Key(x)), Some(PlaneAxis::Key(y))) => {
                self.kind = MapKind::Regime;
                adopt(&mut self.regime.plane, (x, y), ends);
            }
            (Some(x @ PlaneAxis::State(_)), Some(y @ PlaneAxis::State(_))) => {
                self.kind = MapKind::Basins;
                let names = (x.name().to_string(), y.name().to_string());
                adopt(&mut self.basins.plane, names, ends);
            }
            _ => {}
        }
    }
}

/// `plane` over the axes `(x, y)` and their ends, its numbers of values kept.
fn adopt<A: AxisName>(
    plane: &mut Plane<A>,
    (x, y): (A, A),
    (x_from, x_to, y_from, y_to): (f64, f64, f64, f64),
) {
    *plane = Plane {
        x: Some(x),
        x_from: Some(x_from),
        x_to: Some(x_to),
        y: Some(y),
        y_from: Some(y_from),
        y_to: Some(y_to),
        ..plane.clone()
    };
}

/// Whether the next map computes λ, and its measured cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovPlan {
    /// λ in every cell.
    pub on: bool,
    /// Seconds the map takes without λ and with it, once measured.
    pub seconds: Option<(f64, f64)>,
}

impl LyapunovPlan {
    /// In a word or two, for the plane button: "λ on", "no λ", or "λ auto…" while the cost
    /// that decides is not known yet (what it is, is in the menu).
    pub(super) fn brief(&self, when: LyapunovWhen) -> &'static str {
        match (when, self.seconds, self.on) {
            (LyapunovWhen::Auto, None, _) => "λ auto…",
            (_, _, true) => "λ on",
            (_, _, false) => "no λ",
        }
    }
}

/// A duration of seconds, rounded as an estimate is: "0.4 s", "17 s", "3 min", "5 h".
fn seconds_words(seconds: f64) -> String {
    if seconds < 1.0 {
        format!("{seconds:.1} s")
    } else if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.0} min", seconds / 60.0)
    } else {
        format!("{:.0} h", seconds / 3600.0)
    }
}

/// The real-valued keys a regime map can vary, in declaration order.
fn real_keys() -> Vec<Key> {
    Key::all()
        .filter(|k| k.shape() == Shape::Real && k.control().is_some())
        .collect()
}

/// The plane's axes and each cell's stage lengths (in the settings menu), with λ's option
/// and its measured cost beside it.
pub(super) fn plane_controls(
    ui: &mut Ui,
    settings: &mut MapSettings,
    scenario: &Scenario,
    (plan, unknown): (LyapunovPlan, Option<&String>),
) {
    match settings.kind {
        MapKind::Regime => axes_controls(ui, &mut settings.regime.plane, &real_keys(), scenario),
        MapKind::Basins => {
            let names: Vec<String> = maps::state_names(scenario)
                .iter()
                .map(ToString::to_string)
                .collect();
            axes_controls(ui, &mut settings.basins.plane, &names, scenario);
        }
    }
    let lengths = settings.lengths_mut();
    ui.horizontal(|ui| {
        for (label, periods, least, hint) in [
            (
                "transient",
                &mut lengths.transient,
                0,
                "Most mesh periods discarded at each cell",
            ),
            (
                "record",
                &mut lengths.record,
                1,
                "Mesh periods recorded at each cell",
            ),
        ] {
            let mut value = periods.unwrap_or(least);
            let label = ui.label(label);
            ui.add(egui::DragValue::new(&mut value).range(least..=100_000))
                .labelled_by(label.id)
                .on_hover_text(hint);
            *periods = Some(value);
        }
    });
    ui.horizontal(|ui| {
        choice_combo(
            ui,
            "map_lyapunov",
            &mut settings.lyapunov_when,
            "Each cell's Lyapunov exponent tells chaos from quasi-periodic motion where the cell is not periodic; without it such a cell is only \"aperiodic\"",
        );
        let label = ui.label("λ periods");
        ui.add(egui::DragValue::new(&mut settings.lyapunov_periods).range(1..=100_000))
            .labelled_by(label.id)
            .on_hover_text("Mesh periods of the Lyapunov stretch per cell, when it computes λ");
    });
    ui.label(cost_words(plan, unknown, settings.lyapunov_when));
    if settings.kind == MapKind::Regime {
        let start = &mut settings.regime.start;
        let mut walk = *start == Start::Continuation;
        if ui
            .checkbox(&mut walk, "walk rows")
            .on_hover_text("Each cell of a row starts from its left neighbour's end state, as an up sweep (shows hysteresis); off: each from the equilibrium")
            .changed()
        {
            *start = if walk { Start::Continuation } else { Start::Equilibrium };
        }
    }
}

/// What the next map costs, in words: "This plane: ≈ 2 s without λ, ≈ 17 s with it
/// (measured here): λ on, under 60 s"; or why it is not known.
fn cost_words(plan: LyapunovPlan, unknown: Option<&String>, when: LyapunovWhen) -> String {
    let Some((without, with)) = plan.seconds else {
        return unknown.cloned().unwrap_or_default();
    };
    let cost = format!(
        "This plane: ≈ {} without λ, ≈ {} with it (measured here)",
        seconds_words(without),
        seconds_words(with)
    );
    let limit = seconds_words(AUTO_LYAPUNOV_SECONDS);
    match (when, plan.on) {
        (LyapunovWhen::Auto, true) => format!("{cost}: λ on, under {limit}"),
        (LyapunovWhen::Auto, false) => format!("{cost}: λ off, over {limit}"),
        _ => cost,
    }
}

/// The controls of a plane's two axes, each a row: what varies, from, to, values.
fn axes_controls<A: AxisName>(ui: &mut Ui, plane: &mut Plane<A>, names: &[A], scenario: &Scenario) {
    let axes = [
        (
            ("map_x", "x"),
            &mut plane.x,
            &mut plane.x_from,
            &mut plane.x_to,
            &mut plane.x_steps,
        ),
        (
            ("map_y", "y"),
            &mut plane.y,
            &mut plane.y_from,
            &mut plane.y_to,
            &mut plane.y_steps,
        ),
    ];
    for ((salt, word), name, from, to, steps) in axes {
        ui.horizontal(|ui| {
            let shown_name = name.as_ref().map_or("", |n| n.name()).to_string();
            egui::ComboBox::from_id_salt(salt)
                .selected_text(format!("{word}: {shown_name}"))
                .show_ui(ui, |ui| {
                    for option in names {
                        ui.selectable_value(name, Some(option.clone()), option.name());
                    }
                })
                .response
                .on_hover_text(format!("What varies along {word}"));
            let (factor, unit) = geardyn_figure::kinds::shown(&shown_name, scenario);
            let (lo, hi) = (from.unwrap_or(0.0), to.unwrap_or(1.0));
            let speed = ((hi - lo).abs() * factor).max(1e-9) / 100.0;
            for (end, value) in [("from", from), ("to", to)] {
                let mut shown_value = value.unwrap_or(0.0) * factor;
                let label = ui.label(end);
                if ui
                    .add(
                        egui::DragValue::new(&mut shown_value)
                            .speed(speed)
                            .suffix(format!(" {unit}")),
                    )
                    .labelled_by(label.id)
                    .changed()
                {
                    *value = Some(shown_value / factor);
                }
            }
            let label = ui.label("values");
            ui.add(egui::DragValue::new(steps).range(2..=MAX_STEPS))
                .labelled_by(label.id);
        });
    }
}
