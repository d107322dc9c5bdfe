// The optimised site opens offline after its first load: its service worker (www/sw.js) keeps the
// build's files and serves them when no server answers. Only the optimised site has one, so this
// runs where dist/ is scripts/site.sh's build; after scripts/test-browser.sh build (the test page,
// without a service worker) it is skipped.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, launch, openPage, servers } from './common.mjs';
import { SUB_PATH } from './server.mjs';

const SITE = existsSync(join(ROOT, 'dist', 'sw.js'));
const skip = SITE ? false : 'dist/ is the test build, which has no service worker (scripts/site.sh builds the optimised site)';

test('after its first load from a sub-path, the optimised site opens with no server, on the demo clip', { skip }, async () => {
  const srv = await servers();
  const browser = await launch({ webgpu: false });
  try {
    const page = await openPage(browser, srv.app + SUB_PATH);
    // Registered once the engine has loaded, it is active once it has kept every file.
    const scope = await page.evaluate(async () => (await navigator.serviceWorker.ready).scope);
    assert.equal(new URL(scope).pathname, SUB_PATH);
    await srv.close();
    await page.context().setOffline(true);
    await page.reload();
    await page.waitForFunction(() => window.motifReady !== undefined, null, { timeout: 60_000 });
    await page.waitForFunction(() => document.querySelector('#source').textContent.includes('demo.bvh'));
    await page.waitForFunction(() => document.querySelector('#readout').dataset.frame !== undefined);
    const playing = await page.$eval('#readout', (r) => r.dataset.playing);
    await page.keyboard.press(' ');
    await page.waitForFunction((was) => document.querySelector('#readout').dataset.playing !== was, playing);
    // The engine's bundle came from the cache too.
    await page.waitForFunction(() => !document.querySelector('#device').textContent.startsWith('Starting'), null, { timeout: 60_000 });
    assert.deepEqual(page.errors, []);
  } finally {
    await browser.close();
    await srv.close();
  }
});
