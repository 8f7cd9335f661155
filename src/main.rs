//! `geardyn`: the window by default, or a headless subcommand.

use std::io::Write;

use clap::Parser;
use geardyn::cli::{Cli, execute};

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
