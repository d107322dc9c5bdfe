//! The engine worker of the web app: its own wasm bundle, started by `www/worker.js` in a module
//! worker, runs everything that touches the GAN (device, training, generation, model files) and
//! answers the page through `motif_protocol`. Only this bundle carries burn: the page loads
//! without it and becomes usable while this one is still on its way.

#[cfg(target_arch = "wasm32")]
mod compare;
#[cfg(target_arch = "wasm32")]
mod compute;
#[cfg(target_arch = "wasm32")]
mod engine;
#[cfg(target_arch = "wasm32")]
mod handler;
#[cfg(target_arch = "wasm32")]
mod train;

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
    handler::start();
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    eprintln!("motif-worker is the web app's engine for wasm32: scripts/serve.sh builds and serves it");
    std::process::ExitCode::FAILURE
}
