//! `robot` — the `ThinkingCap` robot runtime on the simulated field.

fn main() -> std::process::ExitCode {
    // Ctrl+C ends the run at a cycle boundary, with its summary.
    if let Err(e) = runtime::interrupt::install() {
        eprintln!("robot: cannot catch Ctrl+C ({e}); it will kill the robot at once");
    }
    runtime::cli::main_with(std::env::args_os())
}
