//! The `evalctl` command line: parse arguments, call the library.

use std::process::ExitCode;

fn main() -> ExitCode {
    evalctl::cli::exit_quietly_on_broken_pipe();
    // A shell asking for completions (`COMPLETE=bash evalctl -- …`) is
    // answered here, before anything else is printed.
    clap_complete::CompleteEnv::with_factory(evalctl::cli::command)
        .var(evalctl::cli::complete::VAR)
        .complete();
    let result = evalctl::cli::parse().and_then(|cli| cli.run());
    match result {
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
