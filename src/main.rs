//! The `grit` command-line tool: a thin layer over the `grit_sumo` library.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
