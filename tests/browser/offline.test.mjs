// The builds of index.html open offline after their first load: their service worker (www/sw.js)
// keeps the build's files and serves them when no server answers. These specs run on
// dist-offline/ (scripts/test-browser.sh build: the test page with its service worker), and on
// dist/ too where that is scripts/site.sh's optimised site.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { appendFileSync, copyFileSync, cpSync, existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, relative } from 'node:path';
import { ROOT, launchWithProfile, loadPage, servers } from './common.mjs';
import { SUB_PATH } from './server.mjs';

const TEST_BUILD = join(ROOT, 'dist-offline');
const SITE = join(ROOT, 'dist');
const builds = [TEST_BUILD, ...(existsSync(join(SITE, 'sw.js')) ? [SITE] : [])];

function requireBuild(dir) {
  if (!existsSync(join(dir, 'sw.js'))) throw new Error(`${dir} holds no build with a service worker: run scripts/test-browser.sh build`);
}

/** The requests a first visit of `dir` from SUB_PATH should make: each file of the build once
 * (index.html as the directory). */
function oncePerFile(dir) {
  return new Map(readdirSync(dir).map((name) => [SUB_PATH + (name === 'index.html' ? '' : name), 1]));
}

// One browser with a profile on disk for all: a private window's HTTP cache (in memory) keeps no
// file as large as the engine's wasm, which the service worker would then download again. Each
// spec has servers of its own, so its own origin (service worker, caches). One browser for all:
// in a browser of its own, a spec's update check more often waited a minute (Chromium's doing).
let browser;
before(async () => { browser = await launchWithProfile({ webgpu: false }); });
after(() => browser?.close());

/** Resolves once the page's registration has an active worker and no installing one. */
const settled = (page) => page.evaluate(async () => {
  const registration = await navigator.serviceWorker.ready;
  while (registration.installing) await new Promise((ok) => { setTimeout(ok, 50); });
  return registration.scope;
});

for (const dir of builds) {
  test(`${relative(ROOT, dir)}/: a first visit from a sub-path downloads each file once, and the app then opens with no server, on the demo clip`, { timeout: 180_000 }, async () => {
    requireBuild(dir);
    const srv = await servers({ dist: dir });
    const page = await loadPage(browser.context, srv.app + SUB_PATH);
    try {
      // Registered once the engine has loaded, it is active once it has kept every file.
      assert.equal(new URL(await settled(page)).pathname, SUB_PATH);
      assert.deepEqual(new Map([...srv.requests].sort()), new Map([...oncePerFile(dir)].sort()));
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
      await browser.context.setOffline(false);
      await page.close();
      await srv.close();
    }
  });
}

/** Two deploys made from the test build: each a copy whose page and engine glue carry its mark
 * (`label`), with its service worker filled in again by scripts/offline.mjs, as trunk does. */
function deploys(labels) {
  const root = mkdtempSync(join(tmpdir(), 'motif-deploys-'));
  const made = labels.map((label) => {
    const dir = join(root, label);
    cpSync(TEST_BUILD, dir, { recursive: true });
    const page = join(dir, 'index.html');
    writeFileSync(page, readFileSync(page, 'utf8').replace('<head>', `<head><meta name="motif-test-build" content="${label}">`));
    appendFileSync(join(dir, 'motif-worker.js'), `\nself.motifTestBuild = '${label}';\n`);
    copyFileSync(join(ROOT, 'www', 'sw.js'), join(dir, 'sw.js'));
    execFileSync('node', [join(ROOT, 'scripts', 'offline.mjs')], { env: { ...process.env, TRUNK_STAGING_DIR: dir } });
    const id = readFileSync(join(dir, 'sw.js'), 'utf8').match(/const BUILD = \{"id":"([0-9a-f]+)"/)[1];
    return { dir, label, cache: `motif-${id}` };
  });
  return { made, remove: () => rmSync(root, { recursive: true }) };
}

/** Which deploy the page and its engine worker came from, and the caches the origin keeps. */
async function seen(page) {
  const engine = page.workers().at(-1);
  return {
    page: await page.$eval('meta[name="motif-test-build"]', (m) => m.content),
    engine: await engine.evaluate(() => self.motifTestBuild),
    caches: (await page.evaluate(() => caches.keys())).sort(),
  };
}

/** Has the browser check for a new sw.js now (a visit makes it check when it sees fit: Chromium,
 * once the page's loads are over, not always within a minute), and waits for its install to end.
 * Returns the waiting worker's state (`none` where none installed) and the engine glue that this
 * page gets when it loads it again, as it does to restart its engine. */
const checkForUpdate = (page) => page.evaluate(async () => {
  const registration = await navigator.serviceWorker.getRegistration();
  await registration.update();
  while (registration.installing) await new Promise((ok) => { setTimeout(ok, 50); });
  return { waiting: registration.waiting?.state ?? 'none', glue: (await (await fetch('motif-worker.js')).text()).match(/motifTestBuild = '(\w+)'/)[1] };
});

// In 9 of 35 runs here, Chromium held an update check or a new worker's activation (and the loads
// of the page it then controls) for about a minute: hence the generous waits.
const STALL = 120_000;

async function visit(page) {
  await page.reload();
  await page.waitForFunction(() => window.motifReady !== undefined, null, { timeout: STALL });
  await page.waitForFunction(() => !document.querySelector('#device').textContent.startsWith('Starting'), null, { timeout: STALL });
}

/** Deploys A and B (`change(a, b)` edits them first), the server on A and a page that has loaded
 * A from SUB_PATH and kept it; runs `visits({ a, b, srv, page })`, then closes and deletes them. */
async function fromDeployA(visits, change = () => {}) {
  requireBuild(TEST_BUILD);
  const { made: [a, b], remove } = deploys(['A', 'B']);
  change(a, b);
  const srv = await servers({ dist: a.dir });
  const page = await loadPage(browser.context, srv.app + SUB_PATH);
  try {
    await settled(page);
    await visits({ a, b, srv, page });
    assert.deepEqual(page.errors, []);
  } finally {
    await page.close();
    await srv.close();
    remove();
  }
}

test('a new deploy: an open page stays on its build while the new one installs; the next visit is all the new build, its old cache dropped', { timeout: 360_000 }, () => fromDeployA(async ({ a, b, srv, page }) => {
  await visit(page);
  assert.deepEqual(await seen(page), { page: 'A', engine: 'A', caches: [a.cache] });

  srv.deploy(b.dir);
  srv.requests.clear();
  await visit(page);
  // B installs, then waits: this page and its engine are A's, and what they load stays A's.
  assert.deepEqual(await checkForUpdate(page), { waiting: 'installed', glue: 'A' });
  assert.deepEqual(await seen(page), { page: 'A', engine: 'A', caches: [a.cache, b.cache].sort() });
  // B's install took the unchanged files from the HTTP cache: only the changed ones were downloaded.
  srv.requests.delete(`${SUB_PATH}sw.js`);
  assert.deepEqual(new Map([...srv.requests].sort()), new Map([[SUB_PATH, 1], [`${SUB_PATH}motif-worker.js`, 1]]));

  await visit(page);
  assert.deepEqual(await seen(page), { page: 'B', engine: 'B', caches: [b.cache] });
}));

test('a deploy half done (the new page and service worker, the old engine glue) is not kept: the page stays on its build', { timeout: 240_000 }, () => fromDeployA(async ({ a, b, srv, page }) => {
  srv.deploy(b.dir);
  await visit(page);
  // B's worker finds A's glue where it names its own, in the HTTP cache and on the server: it
  // keeps nothing and is dropped.
  assert.deepEqual(await checkForUpdate(page), { waiting: 'none', glue: 'A' });
  assert.deepEqual(await seen(page), { page: 'A', engine: 'A', caches: [a.cache] });
}, (a, b) => copyFileSync(join(a.dir, 'motif-worker.js'), join(b.dir, 'motif-worker.js'))));
