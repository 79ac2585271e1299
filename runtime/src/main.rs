//! `robot` — the `ThinkingCap` robot runtime on the simulated field.

fn main() -> std::process::ExitCode {
    runtime::cli::main_with(std::env::args_os())
}
