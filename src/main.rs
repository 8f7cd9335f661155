//! `geardyn`: the window by default, or a headless subcommand. The program is a thin client:
//! the physics is the `geardyn` engine crate, the window the `geardyn-gui` crate (behind the
//! default `gui` feature).

mod cli;

use std::io::Write;

use clap::Parser;
use cli::{Cli, execute};

fn main() {
    let cli = Cli::parse();
    if let Err(failure) = execute(cli.command) {
        if let Some(message) = failure.message() {
            // A closed stderr leaves nobody to tell.
            let _ = writeln!(std::io::stderr(), "error: {message}");
        }
        std::process::exit(failure.exit_code());
    }
}
