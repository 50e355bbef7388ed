//! The `aag` command line: parse arguments, run, map errors to exit codes
//! (2 for bad input, 1 for internal failure).

use clap::Parser;

mod cli;

fn main() {
    let cli = cli::Cli::parse();
    match cli::run(cli) {
        Ok(()) => {}
        Err(e) => {
            eprintln!("error: {e}");
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            std::process::exit(cli::exit_code(&e));
        }
    }
}
