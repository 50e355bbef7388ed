//! The `aag` command line: parse arguments, run, map errors to exit codes
//! (2 for bad input, 1 for internal failure).

mod cli;

fn main() {
    let cli = cli::parse();
    match cli::run(cli) {
        Ok(()) => {}
        Err(e) => {
            // The library's messages already end with their cause; print a
            // cause only when the message above does not contain it.
            let mut shown = e.to_string();
            eprintln!("error: {shown}");
            for cause in e.chain().skip(1) {
                let c = cause.to_string();
                if !shown.contains(&c) {
                    eprintln!("  caused by: {c}");
                    shown = c;
                }
            }
            std::process::exit(cli::exit_code(&e));
        }
    }
}
