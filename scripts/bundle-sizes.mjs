// The app's two bundles in a trunk build (dist/ by default): raw, gzip (level 9) and brotli
// (quality 11, what a static host's precompression uses) bytes of each file and of each bundle.
// `node scripts/bundle-sizes.mjs [DIR] [--check site|dev]` prints the table, and with --check fails
// when a bundle is over that build's gzip budget; the browser suite imports `bundles` and `BUDGETS`.
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { brotliCompressSync, constants, gzipSync } from 'node:zlib';

/** Which bundle a file of the build belongs to: the page's (`motif-HASH.js`, `motif-HASH_bg.wasm`)
 * or the engine worker's (`motif-worker.js`, `motif-worker_bg.wasm`, named for worker.js). */
function bundleOf(name) {
  if (/^motif-worker(_bg\.wasm|\.js)$/.test(name)) return 'engine';
  if (/^motif-[0-9a-f]+(_bg\.wasm|\.js)$/.test(name)) return 'ui';
  return null;
}

/** Gzip bytes per bundle: the optimised site's targets (issue 13), and the test build's (no
 * wasm-opt, no LTO: scripts/dev-page.sh), which hold the same split where the suite runs. */
export const BUDGETS = {
  site: { ui: 1_500_000, engine: 3_500_000 },
  dev: { ui: 1_500_000, engine: 5_000_000 },
};

const COMPRESSED = {
  gzip: (bytes) => gzipSync(bytes, { level: 9 }).length,
  brotli: (bytes) => brotliCompressSync(bytes, {
    params: { [constants.BROTLI_PARAM_QUALITY]: 11, [constants.BROTLI_PARAM_SIZE_HINT]: bytes.length },
  }).length,
};

/** `{ ui, engine }`, each `{ files: [{ name, raw, gzip, brotli }], raw, gzip, brotli }`; `kinds`
 * picks the compressions (brotli at quality 11 takes a minute over the test build's engine). */
export function bundles(dir, kinds = ['gzip', 'brotli']) {
  const sizes = (bytes) => Object.fromEntries([['raw', bytes.length], ...kinds.map((k) => [k, COMPRESSED[k](bytes)])]);
  const found = { ui: { files: [] }, engine: { files: [] } };
  for (const name of readdirSync(dir).sort()) {
    const bundle = bundleOf(name);
    if (bundle) found[bundle].files.push({ name, ...sizes(readFileSync(join(dir, name))) });
  }
  for (const [bundle, { files }] of Object.entries(found)) {
    if (files.length !== 2) throw new Error(`${dir} holds ${files.length} files of the ${bundle} bundle, not its js and wasm`);
    for (const key of ['raw', ...kinds]) found[bundle][key] = files.reduce((sum, f) => sum + f[key], 0);
  }
  return found;
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const args = process.argv.slice(2);
  const check = args.includes('--check') ? args[args.indexOf('--check') + 1] : null;
  const dir = args.find((a, i) => !a.startsWith('--') && args[i - 1] !== '--check') ?? 'dist';
  if (check && !BUDGETS[check]) throw new Error(`--check ${check}: the builds with budgets are ${Object.keys(BUDGETS).join(', ')}`);
  const mb = (n) => (n / 1e6).toFixed(2).padStart(8);
  console.log(`bundle sizes in ${dir} (MB):\n  ${'file'.padEnd(28)}      raw     gzip   brotli`);
  const over = [];
  for (const [bundle, sum] of Object.entries(bundles(dir))) {
    for (const f of sum.files) console.log(`  ${f.name.padEnd(28)} ${mb(f.raw)} ${mb(f.gzip)} ${mb(f.brotli)}`);
    console.log(`  ${`${bundle} bundle`.padEnd(28)} ${mb(sum.raw)} ${mb(sum.gzip)} ${mb(sum.brotli)}`);
    if (check && sum.gzip > BUDGETS[check][bundle]) over.push(`the ${bundle} bundle is ${sum.gzip} bytes gzip, over its ${check} budget of ${BUDGETS[check][bundle]}`);
  }
  if (over.length) {
    console.error(over.join('\n'));
    process.exit(1);
  }
}
