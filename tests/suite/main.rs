//! geardyn's integration tests, in one binary (one link instead of one per file): each module
//! is one concern, named for it.

mod atomic;
mod basins;
mod cli;
mod command;
mod edges;
mod ensemble;
mod lessons;
mod linear;
mod lyapunov;
mod maps;
mod model_numbers;
mod orbits;
mod presets;
mod properties;
mod scenario;
mod schema;
mod shards;
mod slurm;
mod software_renderer;
mod solver_accuracy;
mod ui_app;
mod ui_screenshot;
