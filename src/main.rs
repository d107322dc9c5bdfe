//! The `motif` binary: the CLI natively, the web app's page on wasm32 (its engine worker is
//! `crates/worker`). The engines are the workspace's other crates; this package only drives them.

#[cfg(target_arch = "wasm32")]
mod app;
#[cfg(not(target_arch = "wasm32"))]
mod cli;
#[cfg(any(target_arch = "wasm32", test))]
mod player;
#[cfg(any(target_arch = "wasm32", test))]
mod view;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {
    app::start();
}
