//! The JSON summaries of the studies (`FILE.json` beside a continuation's, a map's and a basin
//! picture's CSV), which the Python package hands out as dicts.

use serde::Serialize;

use crate::maps::{self, BasinSpec, Cell, Grid, Label, MapSpec};
use crate::orbits::{Branch, CurvePoint, Curves, Special};
use crate::scenario::{Key, Scenario};

/// The most neutral directions (multipliers 1 of a free coordinate) an orbit of the branch has.
#[must_use]
pub fn neutral_directions(branch: &Branch) -> usize {
    branch
        .points
        .iter()
        .map(|p| p.orbit.neutral)
        .max()
        .unwrap_or(0)
}

/// A map's `FILE.json`: the plane, the counts of each classification and the scenario.
#[derive(Debug, Serialize)]
pub struct MapSummary {
    /// The plane.
    pub grid: Grid,
    /// How each cell started (`equilibrium` or `continuation`).
    pub start: String,
    /// Number of cells.
    pub cells: usize,
    /// Cells per classification label (`period-1`, `chaotic`, …), largest first.
    pub classifications: Vec<(String, usize)>,
    /// Cells that diverged.
    pub diverged: usize,
    /// The geardyn version that made it.
    pub version: &'static str,
    /// The scenario (TOML) of the map's base.
    pub scenario: String,
}

impl MapSummary {
    /// The summary of the map `spec` over `base` with its `cells`.
    #[must_use]
    pub fn of(base: &Scenario, spec: &MapSpec, cells: &[Option<Cell>]) -> Self {
        let mut counts: Vec<(String, usize)> = Vec::new();
        for cell in cells.iter().flatten() {
            let label = cell.classification.label();
            match counts.iter_mut().find(|(l, _)| *l == label) {
                Some((_, n)) => *n += 1,
                None => counts.push((label, 1)),
            }
        }
        counts.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        Self {
            grid: spec.grid.clone(),
            start: spec.start.to_string(),
            cells: cells.len(),
            diverged: cells.iter().flatten().filter(|c| c.diverged()).count(),
            classifications: counts,
            version: env!("CARGO_PKG_VERSION"),
            scenario: base.to_toml(),
        }
    }

    /// "period-1 62 %, chaotic 20 %, …, others 0.8 % (5 classes)": the classes of at least
    /// 0.5 % (`LISTED_SHARE`) of the cells, largest first, the rest summed up.
    #[must_use]
    pub fn shares(&self) -> String {
        let share = |n: usize| n as f64 / self.cells.max(1) as f64;
        let (listed, others): (Vec<_>, Vec<_>) = self
            .classifications
            .iter()
            .partition(|(_, n)| share(*n) >= LISTED_SHARE);
        let mut parts: Vec<String> = listed
            .iter()
            .map(|(label, n)| format!("{label} {}", percent(share(*n))))
            .collect();
        if !others.is_empty() {
            let cells = others.iter().map(|(_, n)| n).sum();
            let classes = others.len();
            let plural = if classes == 1 { "" } else { "es" };
            parts.push(format!(
                "others {} ({classes} class{plural})",
                percent(share(cells))
            ));
        }
        parts.join(", ")
    }
}

/// The least share of a map's cells a class of its headline is listed with.
const LISTED_SHARE: f64 = 0.005;

/// A share as a percentage: whole above 1 %, one decimal below.
fn percent(share: f64) -> String {
    let p = 100.0 * share;
    if p < 1.0 {
        format!("{p:.1} %")
    } else {
        format!("{p:.0} %")
    }
}

/// A sweep's `FILE.json`: the swept key, its values and the scenario, so that its figure
/// (`geardyn plot bifurcation|response`) can be made from the files alone.
#[derive(Debug, Serialize)]
pub struct SweepSummary {
    /// The swept key.
    pub key: String,
    /// Number of parameter values (each direction counted).
    pub values: usize,
    /// The geardyn version that made it.
    pub version: &'static str,
    /// The scenario (TOML).
    pub scenario: String,
}

impl SweepSummary {
    /// The summary of a sweep of `key` over `scenario` at `values` values.
    #[must_use]
    pub fn of(scenario: &Scenario, key: Key, values: usize) -> Self {
        Self {
            key: key.to_string(),
            values,
            version: env!("CARGO_PKG_VERSION"),
            scenario: scenario.to_toml(),
        }
    }
}

/// The curves' `FILE.json`: each curve with its ends and codimension-two points, and the
/// scenario.
#[derive(Debug, Serialize)]
pub struct CurvesSummary {
    /// The x key (the one-parameter continuations').
    pub x: String,
    /// The y key (the seeds').
    pub y: String,
    /// The curves, in the order of the table's `curve` column.
    pub curves: Vec<CurveSummary>,
    /// The seeds' special points that no curve goes through.
    pub stubs: Vec<StubEntry>,
    /// The geardyn version that made it.
    pub version: &'static str,
    /// The scenario (TOML).
    pub scenario: String,
}

/// One curve of special points.
#[derive(Debug, Serialize)]
pub struct CurveSummary {
    /// `fold`, `period-doubling`, `neimark-sacker` or `grazing`.
    pub kind: &'static str,
    /// Period of its orbits, in excitation periods.
    pub period: u32,
    /// Number of points.
    pub points: usize,
    /// Its two ends: where each is (x, y) and why it ended there.
    pub ends: Vec<CurveEnd>,
    /// Its codimension-two points.
    pub codim2: Vec<Codim2Entry>,
}

/// A seed's special point that no curve goes through.
#[derive(Debug, Serialize)]
pub struct StubEntry {
    /// `fold`, `period-doubling`, `neimark-sacker` or `grazing`.
    pub kind: &'static str,
    /// Period of its orbit.
    pub period: u32,
    /// Where the seed is, (x, y).
    pub at: (f64, f64),
    /// What was found there.
    pub why: String,
}

/// One end of a curve.
#[derive(Debug, Serialize)]
pub struct CurveEnd {
    /// The x and y of its last point.
    pub at: (f64, f64),
    /// Why it ended: the plane's edge, closes on itself, …
    pub why: String,
}

/// A codimension-two point of a curve.
#[derive(Debug, Serialize)]
pub struct Codim2Entry {
    /// `cusp`, `fold-flip`, `fold-grazing (mesh 1)`, …
    pub kind: String,
    /// Its x and y (between two curve points: their mean).
    pub at: (f64, f64),
    /// The row of the curve point after it, counted along the curve from 0.
    pub point: usize,
}

impl CurvesSummary {
    /// The summary of the curves `found` of `x` and `y` over `base`.
    #[must_use]
    pub fn of(base: &Scenario, x: Key, y: Key, found: &Curves) -> Self {
        Self {
            x: x.to_string(),
            y: y.to_string(),
            stubs: found
                .stubs
                .iter()
                .map(|s| StubEntry {
                    kind: s.condition.special().word(),
                    period: s.period,
                    at: s.at,
                    why: s.why.clone(),
                })
                .collect(),
            curves: found
                .curves
                .iter()
                .map(|c| {
                    let at =
                        |p: Option<&CurvePoint>| p.map_or((f64::NAN, f64::NAN), |p| (p.x, p.y));
                    CurveSummary {
                        kind: c.condition.special().word(),
                        period: c.period,
                        points: c.points.len(),
                        ends: vec![
                            CurveEnd {
                                at: at(c.points.first()),
                                why: c.ends[0].clone(),
                            },
                            CurveEnd {
                                at: at(c.points.last()),
                                why: c.ends[1].clone(),
                            },
                        ],
                        codim2: c
                            .codim2
                            .iter()
                            .map(|p| Codim2Entry {
                                kind: p.kind.clone(),
                                at: p.at,
                                point: p.index,
                            })
                            .collect(),
                    }
                })
                .collect(),
            version: env!("CARGO_PKG_VERSION"),
            scenario: base.to_toml(),
        }
    }
}

/// A continuation's `FILE.json`: the scenario, and each branch's special points with their
/// multipliers.
#[derive(Debug, Serialize)]
pub struct ContinuationSummary {
    /// The continued key.
    pub key: String,
    /// The scenario (TOML).
    pub scenario: String,
    /// The branches, in the order of the table's `branch` column.
    pub branches: Vec<BranchSummary>,
}

/// One branch of a continuation.
#[derive(Debug, Serialize)]
pub struct BranchSummary {
    /// Period of its orbits, in excitation periods.
    pub period: u32,
    /// Number of points.
    pub points: usize,
    /// Why it ended.
    pub end: String,
    /// The most neutral directions (multipliers 1 of a free coordinate) of its orbits.
    pub neutral_directions: usize,
    /// Its special points.
    pub special_points: Vec<SpecialPoint>,
}

/// A special point of a branch: a fold, a period doubling, a Neimark–Sacker point, a grazing.
#[derive(Debug, Serialize)]
pub struct SpecialPoint {
    /// Its kind (`fold`, `period-doubling`, `neimark-sacker`, `grazing`).
    pub kind: &'static str,
    /// The mesh that grazes (1 or 2), for a grazing.
    pub mesh: Option<usize>,
    /// The key's value there.
    pub value: f64,
    /// Whether the orbit there is stable.
    pub stable: bool,
    /// Its Floquet multipliers, `[re, im]`.
    pub multipliers: Vec<[f64; 2]>,
    /// Its state on the Poincaré section (dimensionless).
    pub state: Vec<f64>,
}

impl ContinuationSummary {
    /// The summary of `branches` of `key` over `scenario`.
    #[must_use]
    pub fn of(scenario: &Scenario, key: Key, branches: &[Branch]) -> Self {
        Self {
            key: key.to_string(),
            scenario: scenario.to_toml(),
            branches: branches
                .iter()
                .map(|b| BranchSummary {
                    period: b.points.first().map_or(0, |p| p.orbit.period),
                    points: b.points.len(),
                    end: b.end.clone(),
                    neutral_directions: neutral_directions(b),
                    special_points: b
                        .points
                        .iter()
                        .filter_map(|p| {
                            let kind = p.special?;
                            Some(SpecialPoint {
                                kind: kind.word(),
                                mesh: match kind {
                                    Special::Grazing { mesh } => Some(mesh + 1),
                                    _ => None,
                                },
                                value: p.param,
                                stable: p.orbit.stable(),
                                multipliers: p
                                    .orbit
                                    .multipliers
                                    .iter()
                                    .map(|m| [m.re, m.im])
                                    .collect(),
                                state: p.orbit.state.clone(),
                            })
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

/// One attractor in a basin picture's `FILE.json`.
#[derive(Debug, Serialize)]
pub struct AttractorEntry {
    /// Its number (the CSV's `attractor` column).
    pub id: usize,
    /// periodic, quasi-periodic, chaotic or aperiodic.
    pub classification: String,
    /// n, for a periodic attractor.
    pub period: Option<usize>,
    /// A Poincaré point on it: state coordinate → value (dimensionless).
    pub point: serde_json::Map<String, serde_json::Value>,
    /// Every Poincaré point of a periodic attractor (n of them), in the order of `point`'s keys.
    pub points: Vec<Vec<f64>>,
    /// Fraction of the cells that settle on it.
    pub basin_fraction: f64,
}

/// A basin picture's `FILE.json`: the plane, the attractors and the scenario.
#[derive(Debug, Serialize)]
pub struct BasinsSummary {
    /// The plane of initial conditions.
    pub grid: Grid,
    /// Number of cells.
    pub cells: usize,
    /// The attractors found.
    pub attractors: Vec<AttractorEntry>,
    /// Fraction of the cells that diverge.
    pub diverged_fraction: f64,
    /// Fraction of the cells on no attractor by the end of their stages.
    pub unsettled_fraction: f64,
    /// Its basin entropy S_b and boundary basin entropy S_bb (docs/model.md (B1)); none when
    /// no whole box fits.
    pub entropy: Option<maps::BasinEntropy>,
    /// The geardyn version that made it.
    pub version: &'static str,
    /// The scenario (TOML) of the picture's base.
    pub scenario: String,
}

impl BasinsSummary {
    /// The summary of `basins` of `spec` over `base`, its entropy with boxes of `entropy_box`
    /// cells.
    #[must_use]
    pub fn of(
        base: &Scenario,
        spec: &BasinSpec,
        basins: &maps::Basins,
        entropy_box: usize,
    ) -> Self {
        let names = maps::state_names(base);
        Self {
            grid: spec.grid.clone(),
            cells: basins.labels.len(),
            attractors: basins
                .attractors
                .iter()
                .map(|a| AttractorEntry {
                    id: a.id,
                    classification: a.classification.name().to_string(),
                    period: a.classification.period(),
                    point: names
                        .iter()
                        .zip(a.points.first().into_iter().flatten())
                        .map(|(n, v)| (n.to_string(), serde_json::json!(v)))
                        .collect(),
                    points: a.points.clone(),
                    basin_fraction: basins.fraction(Label::Attractor(a.id)),
                })
                .collect(),
            diverged_fraction: basins.fraction(Label::Diverged),
            unsettled_fraction: basins.fraction(Label::Unsettled),
            entropy: maps::basin_entropy(&spec.grid, &basins.labels, entropy_box),
            version: env!("CARGO_PKG_VERSION"),
            scenario: base.to_toml(),
        }
    }

    /// "attractor 1 (period-1) 62 %, attractor 2 (period-1) 38 %".
    #[must_use]
    pub fn shares(&self) -> String {
        let mut parts: Vec<String> = self
            .attractors
            .iter()
            .map(|a| {
                let kind = a
                    .period
                    .map_or(a.classification.clone(), |p| format!("period-{p}"));
                format!(
                    "attractor {} ({kind}) {:.1} %",
                    a.id,
                    100.0 * a.basin_fraction
                )
            })
            .collect();
        for (name, f) in [
            ("diverged", self.diverged_fraction),
            ("unsettled", self.unsettled_fraction),
        ] {
            if f > 0.0 {
                parts.push(format!("{name} {:.1} %", 100.0 * f));
            }
        }
        parts.join(", ")
    }

    /// [`maps::BasinEntropy::words`]; empty without a whole box.
    #[must_use]
    pub fn entropy_words(&self) -> String {
        self.entropy
            .as_ref()
            .map_or_else(String::new, maps::BasinEntropy::words)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maps::Axis;
    use crate::scenario::PlaneAxis;

    #[test]
    fn a_maps_headline_lists_the_classes_of_half_a_percent_and_sums_the_rest() {
        let axis = |name| Axis {
            name: PlaneAxis::named(name).expect("an axis"),
            from: 0.0,
            to: 1.0,
            steps: 40,
        };
        let counts = [
            ("period-1", 1000),
            ("chaotic", 570),
            ("period-2", 8),
            ("period-3", 3),
            ("period-8", 2),
            ("period-16", 1),
        ];
        let summary = MapSummary {
            grid: Grid::new(axis("speed"), axis("backlash")).expect("grid"),
            start: "equilibrium".into(),
            cells: 1600,
            classifications: counts.iter().map(|(l, n)| ((*l).to_string(), *n)).collect(),
            diverged: 0,
            version: "",
            scenario: String::new(),
        };
        assert_eq!(
            summary.shares(),
            "period-1 62 %, chaotic 36 %, period-2 0.5 %, others 0.4 % (3 classes)"
        );
    }
}
