//! `scalecert`: thin binary over the library's CLI module.

fn main() -> std::process::ExitCode {
    scalecert::cli::main()
}
