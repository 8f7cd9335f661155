//! geardyn's integration tests, in one binary (one link instead of one per file): each module
//! is one concern, named for it. They drive the engine crate (`geardyn`), the `geardyn`
//! binary and, with the default `gui` feature, the window (`geardyn-gui`).

mod atomic;
mod basins;
mod cli;
mod command;
mod curves;
mod edges;
mod ensemble;
mod figures;
mod gearbox;
mod gearbox_equations;
mod gears;
mod lessons;
mod linear;
mod lyapunov;
mod maps;
mod model_numbers;
mod orbits;
mod presets;
mod properties;
mod requests;
mod scenario;
mod schema;
mod shards;
mod slurm;
#[cfg(feature = "gui")]
mod software_renderer;
mod solver_accuracy;
mod spectrum;
#[cfg(feature = "gui")]
mod ui_app;
#[cfg(feature = "gui")]
mod ui_screenshot;
mod workspace;
mod zero_one;
