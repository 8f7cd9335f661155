//! `geardyn completions SHELL` and `geardyn man`: the shell completions (clap_complete) and
//! the manual pages (clap_mangen), both from the command line's own definition, so they list
//! every subcommand and flag as `--help` does, and the presets as `--preset`'s values.

use std::path::Path;

use clap::CommandFactory;
use clap::builder::PossibleValuesParser;

use geardyn::scenario::PRESETS;

use super::{Cli, Failure, out};

/// The shells completions are written for.
pub type Shell = clap_complete::Shell;

/// The command line's definition, with the preset names as the values `--preset` completes
/// to (the parser that runs keeps geardyn's own message for an unknown one).
fn command() -> clap::Command {
    let presets: Vec<&'static str> = PRESETS.iter().map(|(name, _)| *name).collect();
    let mut command = Cli::command();
    let names: Vec<String> = command
        .get_subcommands()
        .map(|s| s.get_name().to_string())
        .collect();
    for name in names {
        command = command.mut_subcommand(name, |sub| {
            if sub.get_arguments().any(|a| a.get_id() == "preset") {
                sub.mut_arg("preset", |a| {
                    a.value_parser(PossibleValuesParser::new(presets.clone()))
                })
            } else {
                sub
            }
        });
    }
    command
}

/// Prints the completion script for `shell` to standard output.
///
/// # Errors
/// A closed standard output.
pub fn completions(shell: Shell) -> Result<(), Failure> {
    let mut command = command();
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut command, "geardyn", &mut script);
    out::print_bytes(&script)
}

/// Writes `geardyn.1` and a page per subcommand (`geardyn-run.1`, …) into `dir`, or prints
/// `geardyn.1` when no directory is given.
///
/// # Errors
/// An unwritable directory or file.
pub fn man(dir: Option<&Path>) -> Result<(), Failure> {
    let command = command();
    let Some(dir) = dir else {
        return out::print_bytes(&page(&command)?);
    };
    out::create_dir(dir)?;
    out::write(&dir.join("geardyn.1"), &page(&command)?)?;
    let mut written = 1;
    for sub in command.get_subcommands() {
        let name = format!("geardyn-{}", sub.get_name());
        let sub = sub.clone().name(name.clone());
        out::write(&dir.join(format!("{name}.1")), &page(&sub)?)?;
        written += 1;
    }
    out::line(format_args!(
        "{written} manual pages written to {}",
        dir.display()
    ))
}

/// The roff text of `command`'s manual page.
fn page(command: &clap::Command) -> Result<Vec<u8>, Failure> {
    let mut text = Vec::new();
    clap_mangen::Man::new(command.clone())
        .render(&mut text)
        .map_err(anyhow::Error::from)?;
    Ok(text)
}
