// The built site: the page's bundle stays small and free of the engine (burn), and the whole app
// works from a sub-path of its host. This runs on the test build (scripts/test-browser.sh: no
// wasm-opt, no LTO), which has the site's paths; scripts/site.sh checks the optimised bundles'
// budgets itself (scripts/bundle-sizes.mjs --check).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, launch, openPage, servers } from './common.mjs';
import { SUB_PATH } from './server.mjs';
import { BUDGETS, bundles } from '../../scripts/bundle-sizes.mjs';

const DIST = join(ROOT, 'dist');

let srv, browser;
before(async () => { srv = await servers(); browser = await launch({ webgpu: false }); });
after(async () => { await browser?.close(); await srv?.close(); });

test('the page\'s bundle carries no engine, and both keep the test build\'s byte budgets', () => {
  const built = bundles(DIST, ['gzip']);
  const ui = built.ui.files.find((f) => f.name.endsWith('.wasm'));
  // Every crate leaves its source paths in panic locations: none of burn's may be in the page.
  const text = readFileSync(join(DIST, ui.name)).toString('latin1');
  for (const engine of ['burn-', 'cubecl', 'wgpu-']) assert.ok(!text.includes(engine), `the page's wasm names ${engine}`);
  for (const [bundle, budget] of Object.entries(BUDGETS.dev)) {
    assert.ok(built[bundle].gzip <= budget, `${bundle} bundle: ${built[bundle].gzip} bytes gzip, over ${budget}`);
  }
});

test('the site works from a sub-path: every file the page and its engine load comes from there', async () => {
  const responses = [];
  const watch = (page) => page.on('response', (r) => responses.push({ path: new URL(r.url()).pathname, status: r.status() }));
  const page = await openPage(browser, srv.app + SUB_PATH, { watch });
  // The figures of a first load: the page answers input before the engine's bundle is in.
  const interactive = await page.evaluate(() => window.motifReady);
  const panel = await page.textContent('#device');
  await page.waitForFunction(() => !document.querySelector('#device').textContent.startsWith('Starting'), null, { timeout: 60_000 });
  const engine = await page.evaluate(() => performance.now());
  console.log(`from ${SUB_PATH}: interactive at ${interactive.toFixed(0)} ms (training panel then: "${panel}"); engine ready by ${engine.toFixed(0)} ms`);
  const paths = responses.map((r) => r.path);
  for (const file of ['boot.js', 'worker.js', 'motif-worker.js', 'motif-worker_bg.wasm']) {
    assert.ok(paths.includes(SUB_PATH + file), `${SUB_PATH}${file} was loaded`);
  }
  assert.deepEqual(responses.filter((r) => !r.path.startsWith(SUB_PATH) || r.status !== 200), []);
  assert.deepEqual(page.errors, []);
});
