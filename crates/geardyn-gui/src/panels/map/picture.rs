//! The map panel's picture: the cells painted coarse to fine, the cell under the pointer,
//! its tooltip, the live run a click starts from it.

use egui::{Color32, ColorImage};

use crate::command::Command;
use geardyn::maps::{Axis, Basins, Cell, Grid, Label};
use geardyn::model::{Coefficients, build};
use geardyn::request::{BasinsPlan, MapPlan, Plan};
use geardyn::schema::{Value, short_number};
use geardyn_figure::Rgb;

use crate::views::StudyView;

/// What the map panel shows: a regime map and its cells, or a basin picture and its basins.
#[derive(Clone, Copy)]
pub enum Shown<'a> {
    /// A regime map.
    Regime(&'a MapPlan, &'a [Option<Cell>]),
    /// A basin picture.
    Basins(&'a BasinsPlan, &'a Basins),
}

impl<'a> Shown<'a> {
    /// What `view` shows, if it holds a map.
    #[must_use]
    pub fn of(view: &'a StudyView) -> Option<Self> {
        view.regime()
            .map(|(plan, cells)| Self::Regime(plan, cells))
            .or_else(|| {
                view.basins()
                    .map(|(plan, basins)| Self::Basins(plan, basins))
            })
    }

    /// Its grid.
    #[must_use]
    pub fn grid(self) -> &'a Grid {
        match self {
            Self::Regime(plan, _) => &plan.spec.grid,
            Self::Basins(plan, _) => &plan.spec.grid,
        }
    }

    /// The scenario its cells vary.
    #[must_use]
    pub fn scenario(self) -> &'a geardyn::scenario::Scenario {
        match self {
            Self::Regime(plan, _) => plan.base(),
            Self::Basins(plan, _) => plan.base(),
        }
    }
}

/// The image of the grid (row 0 at the bottom): each computed cell paints the block of cells
/// its level stands for until finer cells paint over it, so a partial map is already a
/// picture of the whole plane. Cells not reached by any computed one are transparent.
#[must_use]
pub fn fill_coarse_to_fine(grid: &Grid, colours: &[Option<Rgb>]) -> ColorImage {
    let (nx, ny) = (grid.x.steps, grid.y.steps);
    let top = grid.top_level();
    let mut by_level: Vec<Vec<usize>> = vec![Vec::new(); top as usize + 1];
    for (index, colour) in colours.iter().enumerate() {
        if colour.is_some() {
            by_level[grid.level(index, top) as usize].push(index);
        }
    }
    let mut pixels = vec![Color32::TRANSPARENT; nx * ny];
    for (level, cells) in by_level.iter().enumerate().rev() {
        let block = 1 << level;
        for &index in cells {
            let Some([r, g, b]) = colours[index] else {
                continue;
            };
            let (i, j) = grid.position(index);
            for jj in j..(j + block).min(ny) {
                let row = (ny - 1 - jj) * nx;
                for pixel in &mut pixels[row + i..row + (i + block).min(nx)] {
                    *pixel = Color32::from_rgb(r, g, b);
                }
            }
        }
    }
    ColorImage::new([nx, ny], pixels)
}

/// The cell under plot coordinates (in stored units), if inside the grid.
pub(super) fn cell_at(grid: &Grid, x: f64, y: f64) -> Option<usize> {
    let index = |axis: &Axis, v: f64| {
        let k = ((v - axis.from) / axis.spacing()).round();
        (k >= 0.0 && k < axis.steps as f64).then_some(k as usize)
    };
    Some(index(&grid.y, y)? * grid.x.steps + index(&grid.x, x)?)
}

/// The tooltip of cell `index`.
pub(super) fn describe(
    shown: Shown<'_>,
    index: usize,
    (fx, ux): (f64, &str),
    (fy, uy): (f64, &str),
) -> Vec<String> {
    let grid = shown.grid();
    let (x, y) = grid.values(index);
    let mut lines = vec![format!(
        "{} = {} {ux}, {} = {} {uy}",
        grid.x.name,
        short_number(x * fx),
        grid.y.name,
        short_number(y * fy)
    )];
    match shown {
        Shown::Regime(plan, cells) => match cells.get(index).copied().flatten() {
            None => lines.push("not computed yet".into()),
            Some(cell) => {
                lines.push(cell.classification.label());
                if let Some((lambda, error)) = cell.lyapunov {
                    // The same words as the status strip and `geardyn run`.
                    let s = &plan.base;
                    let coefficients = Coefficients::new(&s.params);
                    let steps =
                        geardyn::simulation::strobe_steps(&coefficients, &s.run, s.run.strobe);
                    lines.push(geardyn::export::lyapunov_words(
                        lambda,
                        error,
                        (steps / u64::from(s.run.steps_per_period)) as u32,
                        geardyn::export::floating_mesh(cell.contact.iter().copied()),
                    ));
                }
                for (mesh, regime) in cell.contact.iter().enumerate() {
                    if let Some(regime) = regime {
                        lines.push(format!("mesh {}: {}", mesh + 1, regime.label()));
                    }
                }
                lines.push(format!(
                    "DTE RMS {:.4}, peak-to-peak {:.4}",
                    cell.dte_rms, cell.dte_peak_to_peak
                ));
            }
        },
        Shown::Basins(_, basins) => lines.push(match basins.labels.get(index).copied().flatten() {
            None => "not computed yet".into(),
            Some(Label::Attractor(id)) => basins.attractors.get(id - 1).map_or_else(
                || format!("attractor {id}"),
                |a| format!("attractor {id}: {}", a.classification.label()),
            ),
            Some(label) => label.word(),
        }),
    }
    lines
}

/// The command a click on cell `index` gives: the live run from that cell (its parameters
/// from the equilibrium, or its initial condition).
pub(super) fn start_from(shown: Shown<'_>, index: usize) -> Command {
    match shown {
        Shown::Regime(plan, _) => {
            let spec = &plan.spec;
            let (x, y) = spec.grid.values(index);
            let changes = vec![(spec.x, Value::Real(x)), (spec.y, Value::Real(y))];
            match plan.base.with(&changes) {
                Ok(cell) => Command::StartFromOrbit {
                    label: "Map cell",
                    state: build(&Coefficients::new(&cell.params)).equilibrium(),
                    changes,
                },
                Err(e) => Command::Refuse(format!("Map cell: {e}")),
            }
        }
        Shown::Basins(plan, _) => {
            let equilibrium = build(&Coefficients::new(&plan.base.params)).equilibrium();
            Command::StartFromOrbit {
                label: "Basin cell",
                changes: Vec::new(),
                state: plan.spec.initial_state(&equilibrium, index),
            }
        }
    }
}
