//! `bdtm`: the Bekker Derived Terramechanics Model on the command line.
//!
//! The binary parses and checks its arguments, reads files and writes output; everything
//! else is the libraries' (`bekker-report`, `bekker-files`, `bekker-study`, `bekker-charts`).
//! One module per subcommand (`cli/`), the arguments in
//! `cli/args.rs`, file reading and writing in `cli/output.rs`. Exit codes: 0 on success, 1 on
//! an IO error (a file that cannot be read or written), 2 on bad input (arguments, scenario
//! files, values); a standard output closed by its reader (`bdtm … | head`) ends the command
//! quietly with 0.

use std::process::ExitCode;

use clap::Parser as _;

mod cli;

use cli::args::{Cli, Command};
use cli::output::{Failure, emit};

fn main() -> ExitCode {
    let cli = Cli::parse();
    // The server stops on its own signal handler; every other command removes what it was
    // writing.
    if !matches!(cli.command, Some(Command::Serve(_))) {
        cli::output::remove_temporaries_on_signals();
    }
    let result = match &cli.command {
        None => cli::run::golden(&cli.output),
        Some(Command::Run { scenario, output }) => cli::run::run(scenario, output),
        Some(Command::Soils { format }) => cli::run::soils(*format),
        Some(Command::Chart(args)) => cli::chart::charts(args),
        Some(Command::Fit(args)) => cli::fit::fit(args),
        Some(Command::Sweep(args)) => cli::sweep::sweep(args),
        Some(Command::Risk(args)) => cli::risk::risk(args),
        Some(Command::Serve(args)) => cli::serve::serve(args),
    }
    .and_then(|(text, target)| emit(&text, target.as_deref()));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            eprintln!("bdtm: error: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Io(message)) => {
            eprintln!("bdtm: error: {message}");
            ExitCode::from(1)
        }
        Err(Failure::ClosedOutput) => ExitCode::SUCCESS,
    }
}
