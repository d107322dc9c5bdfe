//! The `motif` binary: the CLI natively, the web app on wasm32. The engines are the workspace's
//! other crates; this package only drives them.

#[cfg(target_arch = "wasm32")]
mod app;
#[cfg(not(target_arch = "wasm32"))]
mod cli;
#[cfg(any(target_arch = "wasm32", test))]
mod player;
#[cfg(any(target_arch = "wasm32", test))]
mod protocol;
mod variations;
#[cfg(any(target_arch = "wasm32", test))]
mod view;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {
    // Without an explicit call, wasm-ld treats the binary as a "command" and re-runs every static
    // constructor (cubecl's kernel registries) at the start of each call from JS into wasm, which
    // makes every callback slower than the last. One call here, before anything else, stops that.
    unsafe extern "C" {
        fn __wasm_call_ctors();
    }
    // SAFETY: runs the linker-generated constructors exactly once, before any other Rust code.
    unsafe { __wasm_call_ctors() };
    app::start();
}
