//! `scalecert`: the command line. Its module `cli` belongs to this binary, not to the
//! library's API: it parses arguments, reads and writes files, prints, and maps outcomes to
//! exit codes; all the work is the library's.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
