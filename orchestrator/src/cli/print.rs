//! Standard output for the library's writers, as `print!` writes it: a
//! failure (a closed pipe) ends evalctl the way a failed `print!` does, which
//! [`crate::cli::exit_quietly_on_broken_pipe`] turns into status 141 for a broken
//! pipe. The commands that printed with `println!` before their output moved
//! into the library keep that behaviour through it.

use std::io::Write;

/// Standard output that panics with `print!`'s message when writing fails.
pub struct Stdout;

impl Write for Stdout {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if let Err(e) = std::io::stdout().write_all(buf) {
            panic!("failed printing to stdout: {e}");
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if let Err(e) = std::io::stdout().flush() {
            panic!("failed printing to stdout: {e}");
        }
        Ok(())
    }
}
