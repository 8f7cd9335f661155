//! `geardyn`: the window by default, or a headless subcommand.

use clap::Parser;
use geardyn::cli::{Cli, Command, GuiArgs, execute};

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        None => geardyn::ui::launch(&GuiArgs::default()),
        Some(Command::Gui(args)) => geardyn::ui::launch(&args),
        Some(command) => execute(command),
    };
    if let Err(failure) = result {
        eprintln!("error: {failure}");
        std::process::exit(failure.exit_code());
    }
}
