//! A basin picture: a grid of initial conditions on the Poincaré section over two state
//! coordinates (the others at the static equilibrium), the attractor each settles on. Its
//! units are its cells (each unit's row the cell's probe), so it shards and resumes.

use serde::{Deserialize, Serialize};

use crate::export::{BasinsSummary, Table};
use crate::maps::{self, Attractor, BasinSpec, Basins, Label, Probe};
use crate::scenario::Scenario;
use crate::simulation::Monitor;

use super::plane::{LENGTH_FIELDS, plane_fields};
use super::units::{self, LineSink, Units};
use super::{
    CellLengths, Field, Headline, Plan, Plane, RequestError, Study, StudyError, StudyKind, Takes,
};

/// A basin picture: a grid of initial conditions on the Poincaré section over two state
/// coordinates (the others at the static equilibrium), the attractor each settles on.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(default)]
pub struct BasinsRequest {
    /// The plane: two state coordinates (e.g. z1 and z1_dot; dimensionless, b_c and b_c per
    /// unit τ) and their ranges; the others start at the static equilibrium. Which
    /// coordinates there are is the scenario's model's, so the axes are names until the
    /// request is checked against it.
    #[cfg_attr(feature = "clap", command(flatten))]
    #[serde(flatten)]
    pub plane: Plane<String>,
    /// Stage lengths of each cell.
    #[cfg_attr(feature = "clap", command(flatten))]
    #[serde(flatten)]
    pub lengths: CellLengths,
    /// Side ε of the boxes of the basin entropy, in cells (docs/model.md (B1); default 5).
    #[cfg_attr(feature = "clap", arg(long, allow_negative_numbers = true,
        value_parser = super::parser::<usize>(Field::EntropyBox, ENTROPY_BOX)))]
    pub entropy_box: Option<usize>,
}

/// The box side of the basin entropy, cells.
pub const ENTROPY_BOX: Takes = Takes::Count {
    least: 1,
    most: 1000,
};

impl Study for BasinsRequest {
    const KIND: StudyKind = StudyKind::Basins;
    type Plan = BasinsPlan;

    fn fields() -> Vec<(Field, Takes)> {
        let mut fields = plane_fields(Takes::Name).to_vec();
        fields.extend(LENGTH_FIELDS);
        fields.push((Field::EntropyBox, ENTROPY_BOX));
        fields
    }

    /// The scenario with the cells' stage lengths and the checked picture.
    ///
    /// # Errors
    /// An axis given by neither the request nor the scenario, a name that is not a state
    /// coordinate, a bad grid, a stage length outside its range.
    fn plan(&self, scenario: &Scenario) -> Result<BasinsPlan, RequestError> {
        let (grid, _) = self.plane.grid(scenario)?;
        let base = self.lengths.apply(scenario)?;
        let spec = BasinSpec::new(&base, grid).map_err(|e| RequestError::NotState {
            field: if e.axis == "x" { Field::X } else { Field::Y },
            name: e.name,
            available: e.available,
        })?;
        let entropy_box = match self.entropy_box {
            Some(cells) => ENTROPY_BOX.count(Field::EntropyBox, cells)?,
            None => maps::DEFAULT_BOX_CELLS,
        };
        Ok(BasinsPlan {
            base,
            spec,
            entropy_box,
        })
    }
}

/// A checked basin picture.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinsPlan {
    /// The scenario with the cells' stage lengths.
    pub base: Scenario,
    /// The picture.
    pub spec: BasinSpec,
    /// Side ε of the basin entropy's boxes, cells (B1).
    pub entropy_box: usize,
}

impl Plan for BasinsPlan {
    type Update = (Vec<(usize, Label)>, Vec<Attractor>);
    type Found = Basins;
    type Summary = BasinsSummary;

    fn base(&self) -> &Scenario {
        &self.base
    }

    fn run(
        &self,
        monitor: &dyn Monitor,
        sink: &mut dyn FnMut((Vec<(usize, Label)>, Vec<Attractor>)),
    ) -> Result<Basins, StudyError> {
        let basins = maps::basins(
            &self.base,
            &self.spec,
            monitor,
            &mut |labels, attractors| {
                sink((labels.to_vec(), attractors.to_vec()));
            },
        )?;
        Ok(basins)
    }

    fn empty(&self) -> Basins {
        Basins::empty(self.spec.grid.len())
    }

    fn absorb(&self, basins: &mut Basins, (labels, attractors): &Self::Update) {
        for (index, label) in labels {
            if let Some(slot) = basins.labels.get_mut(*index) {
                *slot = Some(*label);
            }
        }
        basins.attractors.clone_from(attractors);
    }

    fn table(&self, basins: &Basins) -> Table {
        maps::basins_table(&self.spec.grid, &basins.labels, &basins.attractors)
    }

    fn summary(&self, basins: &Basins) -> BasinsSummary {
        BasinsSummary::of(&self.base, &self.spec, basins, self.entropy_box)
    }

    fn headline(&self, basins: &Basins) -> Headline {
        let grid = &self.spec.grid;
        let summary = self.summary(basins);
        let entropy = summary.entropy_words();
        Headline {
            what: format!("{} cells of {} × {}", grid.len(), grid.x.name, grid.y.name),
            details: if entropy.is_empty() {
                format!(": {}", summary.shares())
            } else {
                format!(": {}; {entropy}", summary.shares())
            },
        }
    }

    fn grid(&self) -> Option<&maps::Grid> {
        Some(&self.spec.grid)
    }

    fn units(&self) -> Result<&dyn Units<Found = Basins>, super::RunsWhole> {
        Ok(self)
    }
}

/// Writes the line of cell `cell`'s probe: `cell,` and its row.
fn write_probe(text: &mut String, cell: usize, probe: &Probe) {
    use std::fmt::Write as _;
    let _ = write!(text, "{cell},");
    probe.write_row(text);
}

impl Units for BasinsPlan {
    type Found = Basins;

    fn count(&self) -> usize {
        self.spec.grid.len()
    }

    fn identity(&self) -> u64 {
        units::identity(
            &self.base,
            &format!("basins {:016x}", self.spec.grid.hash()),
        )
    }

    /// The probes of the wanted cells: of the finest level those alone, of the coarser levels
    /// (which every run computes whole, a quarter of the cells, for the attractors the finer
    /// cells settle on early) those that are wanted.
    fn run_units(
        &self,
        wanted: &(dyn Fn(usize) -> bool + Sync),
        monitor: &dyn Monitor,
        sink: &mut LineSink<'_>,
    ) -> Result<bool, StudyError> {
        let finished = maps::basin_probes(&self.base, &self.spec, wanted, monitor, &mut |probes| {
            sink(&units::lines(probes, write_probe))
        });
        Ok(finished?)
    }

    fn run_all(
        &self,
        monitor: &dyn Monitor,
        sink: &mut LineSink<'_>,
    ) -> Result<Option<Basins>, StudyError> {
        let (basins, finished) =
            maps::basins_probed(&self.base, &self.spec, monitor, &mut |probes| {
                sink(&units::lines(probes, write_probe))
            })?;
        Ok(finished.then_some(basins))
    }

    fn assemble(&self, rows: &[(usize, String)]) -> Result<Basins, StudyError> {
        let probes = rows
            .iter()
            .map(|(cell, row)| Probe::parse(row).map(|p| (*cell, p)))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| StudyError::Rows(e.to_string()))?;
        Ok(maps::basins_from_probes(&self.base, &self.spec, &probes)?)
    }
}
