// Times the wasm build of the BVH reader in Node on the same enlarged files as
// benches/bvh_read.rs (each real sample's header, then its data lines repeated).
//   cargo build --release --target wasm32-unknown-unknown --manifest-path benches/wasm-reader/Cargo.toml --target-dir target/wasm-reader
//   node benches/wasm-reader/bench.mjs target/wasm-reader/wasm32-unknown-unknown/release/motif_wasm_reader.wasm [MEGABYTES]
// (default 64 MB; 1 MB = 10^6 bytes)
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const [wasmPath, megabytes = '64'] = process.argv.slice(2);
const samples = join(dirname(fileURLToPath(import.meta.url)), '../../../shared/bvh');
if (!existsSync(samples)) {
  console.log(`skipped: ${samples} is absent, so there is nothing to measure`);
  process.exit(0);
}
const { instance } = await WebAssembly.instantiate(readFileSync(wasmPath));
const { memory, input, parse } = instance.exports;

// Same rule as enlarge() in benches/bvh_read.rs.
function enlarge(text, size) {
  const motion = text.indexOf('MOTION');
  const [, , timeLine, data] = splitn(text.slice(motion), '\n', 4);
  const copies = Math.max(1, Math.ceil(size / Buffer.byteLength(data)));
  const frames = copies * data.split('\n').filter((l) => l.trim() !== '').length;
  return { text: `${text.slice(0, motion)}MOTION\nFrames: ${frames}\n${timeLine}\n${data.repeat(copies)}`, frames };
}

function splitn(s, sep, n) {
  const parts = [];
  while (parts.length < n - 1) {
    const i = s.indexOf(sep);
    if (i < 0) break;
    parts.push(s.slice(0, i));
    s = s.slice(i + sep.length);
  }
  return [...parts, s];
}

let totalBytes = 0, totalSeconds = 0;
console.log(`${'file (enlarged)'.padEnd(36)} ${'MB'.padStart(8)} ${'wasm read MB/s'.padStart(15)}`);
for (const name of readdirSync(samples).filter((n) => n.endsWith('.bvh')).sort()) {
  const { text, frames } = enlarge(readFileSync(join(samples, name), 'utf8'), Number(megabytes) * 1e6);
  const bytes = new TextEncoder().encode(text);
  let best = Infinity;
  for (let run = 0; run < 3; run++) {
    const at = input(bytes.length); // may grow (and so replace) memory.buffer
    new Uint8Array(memory.buffer, at, bytes.length).set(bytes);
    const start = performance.now();
    const result = Number(parse());
    best = Math.min(best, (performance.now() - start) / 1000);
    if (result !== frames) throw new Error(`${name}: parse returned ${result}, expected ${frames} frames`);
  }
  totalBytes += bytes.length;
  totalSeconds += best;
  console.log(`${name.padEnd(36)} ${(bytes.length / 1e6).toFixed(1).padStart(8)} ${(bytes.length / 1e6 / best).toFixed(0).padStart(15)}`);
}
console.log(`${'all'.padEnd(36)} ${(totalBytes / 1e6).toFixed(1).padStart(8)} ${(totalBytes / 1e6 / totalSeconds).toFixed(0).padStart(15)}`);
