// The engine worker: loads the engine's own wasm (crates/worker, burn and the GAN), which trunk
// writes beside this file under its crate's name. Paths are relative to this script, so the site
// works from any sub-path.
const { default: init } = await import('./motif-worker.js');
await init({ module_or_path: new URL('motif-worker_bg.wasm', import.meta.url) });
