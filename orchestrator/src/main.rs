//! The `evalctl` command line: parse arguments, call the library.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = evalctl::cli::Cli::parse();
    match cli.command.run() {
        Ok(code) => code,
        Err(err) if err.downcast_ref::<evalctl::exec::Interrupted>().is_some() => {
            eprintln!("evalctl: {err:#}");
            ExitCode::from(130)
        }
        Err(err) => {
            eprintln!("evalctl: error: {err:#}");
            ExitCode::from(2)
        }
    }
}
