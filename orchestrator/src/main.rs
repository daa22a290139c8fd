//! The `evalctl` command line: parse arguments, call the library.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    evalctl::cli::exit_quietly_on_broken_pipe();
    let cli = evalctl::cli::Cli::parse();
    match cli.run() {
        Ok(code) => code,
        Err(err) if err.downcast_ref::<evalctl::exec::Interrupted>().is_some() => {
            eprintln!("evalctl: {}", evalctl::cli::error_text(&err));
            ExitCode::from(130)
        }
        Err(err) => {
            eprintln!("evalctl: error: {}", evalctl::cli::error_text(&err));
            ExitCode::from(2)
        }
    }
}
