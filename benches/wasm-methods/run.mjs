// Times the plain-Rust methods and metrics compiled to wasm32, in Node (V8, as in Chromium).
//   cargo build --release --target wasm32-unknown-unknown   (in this folder; add
//     RUSTFLAGS="-C target-feature=+simd128" for the SIMD figures)
//   node run.mjs $CARGO_TARGET_DIR/wasm32-unknown-unknown/release/motif_wasm_methods_bench.wasm ../../../shared/bvh
import { readFileSync, existsSync } from 'node:fs';

const [wasmPath, bvhDir] = process.argv.slice(2);
const { instance } = await WebAssembly.instantiate(readFileSync(wasmPath), { env: { now: () => performance.now() } });
const api = instance.exports;
const methods = ['resample', 'drop', 'seam', 'match'];
const clips = [
  ['cmu_131_03 (1000 frames, 120 fps)', 'cmu_131_03_3dsmax_friendly.bvh', 0, 0],
  ['cmu_01_01 (1000 frames as 30 fps)', 'cmu_01_01_fairmotion.bvh', 1, 30],
];
const best = (f) => Math.min(f(), f(), f());

console.log('| clip | method | 0.5× (ms) | 2× (ms) | metrics of the 2× result (ms) |');
console.log('|---|---|---:|---:|---:|');
for (const [name, file, skip, fps] of clips) {
  const path = `${bvhDir}/${file}`;
  if (!existsSync(path)) { console.log(`skipped ${name}: ${path} is absent`); continue; }
  const text = readFileSync(path);
  const at = api.text_buffer(text.length); // may grow memory: take the buffer afterwards
  new Uint8Array(api.memory.buffer, at, text.length).set(text);
  const frames = api.load(skip, 1000, fps);
  if (frames < 0) throw new Error(`${file} does not parse`);
  methods.forEach((method, k) => {
    const short = best(() => api.run_method(k, frames >> 1, 1n));
    const long = best(() => api.run_method(k, 2 * frames, 1n));
    const metrics = best(() => api.evaluate_last());
    console.log(`| ${name} | ${method} | ${short.toFixed(1)} | ${long.toFixed(1)} | ${metrics.toFixed(1)} |`);
  });
}
