// Shared set-up for the browser specs: Debian's Chromium driven by playwright-core, the test
// servers, artifacts, and Motif's own reader for downloaded files.
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, unlinkSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServers } from './server.mjs';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const SHARED_BVH = resolve(ROOT, '../shared/bvh');
export const ARTIFACTS = join(ROOT, 'test-artifacts');
mkdirSync(ARTIFACTS, { recursive: true });

/** The short real clip every training spec uses (75 frames, 24 joints, mixed Euler orders). */
export const CLIP = 'pybvh_bvh_example_mixed_orders.bvh';
export const haveShared = existsSync(join(SHARED_BVH, CLIP));
// As in the Rust suite (crates/testdata): under CI an absent shared clip fails the run, not skips.
const required = (v) => v !== undefined && v !== '' && v !== '0' && v !== 'false';
if (!haveShared && (required(process.env.CI) || required(process.env.MOTIF_REQUIRE_SHARED))) {
  throw new Error(`${join(SHARED_BVH, CLIP)} is absent, and CI=true or MOTIF_REQUIRE_SHARED=1 requires it`);
}

/** Training specs allow this long for the tiny test preset on SwiftShader or wasm CPU. */
export const TRAIN_TIMEOUT = 240_000;

/** The test servers (server.mjs) on a build: dist/ unless told. */
export async function servers({ dist = join(ROOT, 'dist') } = {}) {
  return startServers({ dist, bvh: SHARED_BVH });
}

function chromiumOptions({ webgpu }) {
  const args = [
    '--headless=new', '--no-sandbox', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--no-first-run',
  ];
  if (webgpu) args.push('--enable-unsafe-webgpu');
  return { executablePath: '/usr/bin/chromium', args, headless: true };
}

const CONTEXT = { viewport: { width: 1280, height: 720 }, acceptDownloads: true };

/** Chromium with (`webgpu: true`, SwiftShader's adapter) or without WebGPU (the CPU path). */
export async function launch({ webgpu }) {
  // playwright gives every launch a fresh temporary profile (the --user-data-dir of toolchain.md),
  // and each of its contexts is a private window's: its HTTP cache is in memory and keeps no file
  // over about 6.5 MB.
  return chromium.launch(chromiumOptions({ webgpu }));
}

/** Chromium as a visitor runs it: a fresh profile on disk, with its disk HTTP cache. Returns its
 * one context and `close()`, which closes it and deletes the profile. */
export async function launchWithProfile({ webgpu }) {
  const profile = mkdtempSync(join(tmpdir(), 'motif-profile-'));
  const context = await chromium.launchPersistentContext(profile, { ...chromiumOptions({ webgpu }), ...CONTEXT });
  const close = async () => {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  };
  return { context, close };
}

/** A page in a new context of `browser` (see `loadPage`). */
export async function openPage(browser, url, options) {
  return loadPage(await browser.newContext(CONTEXT), url, options);
}

/** A page of `context` that records long tasks and console errors from the very start; `init`
 * runs in it before any of the page's own scripts, and `watch(page)` here before it loads. */
export async function loadPage(context, url, { init, watch } = {}) {
  const page = await context.newPage();
  page.errors = [];
  page.on('pageerror', (e) => page.errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') page.errors.push(m.text()); });
  await page.addInitScript(() => {
    window.__longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longTasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  });
  if (init) await page.addInitScript(init);
  watch?.(page);
  await page.goto(url);
  await page.waitForFunction(() => window.motifReady !== undefined, null, { timeout: 60_000 });
  return page;
}

export async function screenshot(page, name) {
  await page.screenshot({ path: join(ARTIFACTS, `${name}.png`) });
}

/** The app's link that opens `name` of ../shared/bvh, as served by `servers()` (a ?clip= link). */
export function sharedClipLink(srv, name) {
  return `${srv.app}/?clip=${encodeURIComponent(`${srv.app}/bvh/${name}`)}`;
}

/** The servers, a WebGPU browser and a page on the shared clip from a ?clip= link (so results can
 * be shared), trained with the tiny preset at `frames`: `{ srv, browser, page }`. */
export async function trainedOnSharedClip(frames) {
  const srv = await servers();
  const browser = await launch({ webgpu: true });
  try {
    const page = await openPage(browser, sharedClipLink(srv, CLIP));
    await page.waitForFunction((clip) => document.querySelector('#source').textContent.includes(clip), CLIP);
    await train(page, frames);
    return { srv, browser, page };
  } catch (error) {
    await browser.close();
    await srv.close();
    throw error;
  }
}

/** Drops `content` (text, or bytes as a Buffer or Uint8Array) as a file named `name` on the page
 * through a real DataTransfer drop event. */
export async function dropFile(page, name, content) {
  const data = typeof content === 'string' ? { text: content } : { bytes: Array.from(content) };
  const transfer = await page.evaluateHandle(([name, data]) => {
    const transfer = new DataTransfer();
    transfer.items.add(new File([data.text ?? new Uint8Array(data.bytes)], name, { type: 'text/plain' }));
    return transfer;
  }, [name, data]);
  await page.dispatchEvent('.app', 'dragover', { dataTransfer: transfer });
  await page.dispatchEvent('.app', 'drop', { dataTransfer: transfer });
}

export function readShared(name) {
  return readFileSync(join(SHARED_BVH, name), 'utf8');
}

/** Frame count of a BVH file according to `motif inspect` (the native reader). */
export function inspectFrames(path) {
  const out = execFileSync(motifBinary(), ['inspect', path], { encoding: 'utf8' });
  const match = out.match(/^frames:\s*(\d+)/m);
  if (!match) throw new Error(`motif inspect printed no frame count:\n${out}`);
  return Number(match[1]);
}

/** Sets the target length in frames, trains with the tiny preset while the clip plays, and waits
 * until trained. Returns the training window and, with `trace`, the main thread's tasks during it. */
export async function train(page, frames, { during, trace = false } = {}) {
  await page.selectOption('#length-unit', 'frames');
  await page.fill('#length-value', String(frames));
  await page.selectOption('#preset', 'tiny');
  await page.waitForFunction(() => !document.querySelector('#train').disabled); // the worker found its device
  if ((await page.textContent('#play')) !== 'Pause') await page.keyboard.press(' ');
  return span(page, async () => {
    await page.click('#train');
    await page.waitForSelector('#progress', { timeout: 30_000 });
    await during?.();
    await page.waitForFunction(() => document.querySelector('#train-state')?.dataset.state === 'trained', null, {
      timeout: TRAIN_TIMEOUT,
    });
  }, { trace });
}

/** Runs `work` on `page`; returns its window and, with `trace`, the main thread's tasks during it. */
export async function span(page, work, { trace = false } = {}) {
  const browser = page.context().browser();
  const path = join(ARTIFACTS, `trace-${Date.now()}.json`);
  // `toplevel` holds every task with its CPU time, and little else (about 1 MB a second).
  if (trace) await browser.startTracing(page, { path, categories: ['toplevel'] });
  const start = await page.evaluate(() => performance.now());
  await work();
  const end = await page.evaluate(() => performance.now());
  if (!trace) return { start, end };
  await browser.stopTracing();
  const tasks = mainThreadTasks(JSON.parse(readFileSync(path, 'utf8')));
  unlinkSync(path);
  return { start, end, tasks };
}

/** The renderer main thread's tasks from a Chromium trace: wall and CPU milliseconds of each. */
function mainThreadTasks(trace) {
  const events = trace.traceEvents ?? trace;
  const main = new Set(events.filter((e) => e.name === 'thread_name' && e.args?.name === 'CrRendererMain').map((e) => `${e.pid}:${e.tid}`));
  return events
    .filter((e) => e.ph === 'X' && e.name === 'ThreadControllerImpl::RunTask' && main.has(`${e.pid}:${e.tid}`))
    .map((e) => ({ wall: e.dur / 1000, cpu: (e.tdur ?? e.dur) / 1000 }));
}

/** Long tasks (≥ 50 ms wall, as the page's PerformanceObserver saw them) that started in [start, end]. */
export async function longTasks(page, { start, end }) {
  return page.evaluate(([s, e]) => window.__longTasks.filter((t) => t.start >= s && t.start <= e), [start, end]);
}

/** How the page's main thread did while training: long tasks as the page saw them (≥ 50 ms wall,
 * PerformanceObserver) and the most CPU time any one task took (its own work, whatever the load). */
export async function responsiveness(page, span) {
  const seen = await longTasks(page, span);
  return {
    longTasks: seen.length,
    longestWall: Math.max(0, ...seen.map((t) => t.duration)),
    longestCpu: Math.max(0, ...span.tasks.map((t) => t.cpu)),
    tasks: span.tasks.length,
  };
}

/** Clicks Download and saves the file under test-artifacts; returns its path. */
export async function download(page, name) {
  const [file] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
  const path = join(ARTIFACTS, name);
  await file.saveAs(path);
  return { path, suggested: file.suggestedFilename() };
}

/** Generates with `seed` (after training's automatic first result) and waits for that result. */
export async function generate(page, seed) {
  await page.waitForSelector('#result-info');
  await page.fill('#seed', String(seed));
  await page.click('#generate');
  await page.waitForFunction((s) => document.querySelector('#result-info')?.textContent.includes(`seed ${s},`), seed);
}

/** The light theme's first-track and planted-foot colours (src/app/viewer.rs), for `colourPixels`. */
export const TRACK = [[0x2f, 0x6f, 0xde]];
export const PLANTED = [[0xe0, 0x56, 0x1b]];

/** Where a canvas screenshot (PNG, base64) has pixels of any of `colours` ([r, g, b] each): how many,
 * their bounding box [x0, y0, x1, y1], and the centre of those near the first found. */
// Every track colour of the viewer, light and dark themes (viewer.rs).
const TRACK_COLOURS = [
  [0x2f, 0x6f, 0xde], [0x8e, 0x3b, 0xd1], [0x1e, 0x8a, 0x4c], [0xc2, 0x41, 0x0c], [0x0e, 0x74, 0x90], [0xa2, 0x1c, 0xaf],
  [0x6b, 0x9c, 0xff], [0xc0, 0x84, 0xfc], [0x5f, 0xd3, 0x8d], [0xfb, 0x92, 0x3c], [0x38, 0xbd, 0xf8], [0xf4, 0x72, 0xb6],
];

/** The viewer's viewport cells for `tracks` side by side (view::viewports), in page CSS pixels. */
export async function viewerCells(page, tracks) {
  const box = await page.locator('#viewer').boundingBox();
  const columns = tracks <= 3 ? tracks : Math.ceil(tracks / 2);
  const rows = Math.ceil(tracks / columns);
  const [w, h] = [box.width / columns, box.height / rows];
  return Array.from({ length: tracks }, (_, i) => ({ x: box.x + (i % columns) * w, y: box.y + Math.floor(i / columns) * h, width: w, height: h }));
}

/** How many pixels of a track colour each of the `tracks` cells holds, below its three label lines
 * (labels share the colour). */
export async function figurePixels(page, tracks) {
  const counts = [];
  for (const cell of await viewerCells(page, tracks)) {
    const clip = { x: cell.x + 2, y: cell.y + 60, width: cell.width - 4, height: cell.height - 62 };
    const png = (await page.screenshot({ clip })).toString('base64');
    counts.push((await colourPixels(page, png, TRACK_COLOURS)).count);
  }
  return counts;
}

export async function colourPixels(page, png, colours) {
  return page.evaluate(async ([png, colours]) => {
    const image = new Image();
    image.src = `data:image/png;base64,${png}`;
    await image.decode();
    const canvas = new OffscreenCanvas(image.width, image.height);
    const c = canvas.getContext('2d');
    c.drawImage(image, 0, 0);
    const { data } = c.getImageData(0, 0, image.width, image.height);
    const found = [];
    for (let y = 0; y < image.height; y++) {
      for (let x = 0; x < image.width; x++) {
        const i = 4 * (y * image.width + x);
        if (colours.some(([r, g, b]) => Math.abs(data[i] - r) + Math.abs(data[i + 1] - g) + Math.abs(data[i + 2] - b) < 40)) found.push([x, y]);
      }
    }
    if (found.length === 0) return { count: 0, width: image.width, height: image.height };
    const box = found.reduce(([x0, y0, x1, y1], [x, y]) => [Math.min(x0, x), Math.min(y0, y), Math.max(x1, x), Math.max(y1, y)],
      [Infinity, Infinity, -1, -1]);
    const near = found.filter(([x, y]) => Math.hypot(x - found[0][0], y - found[0][1]) < 16);
    const centre = [near.reduce((s, p) => s + p[0], 0) / near.length, near.reduce((s, p) => s + p[1], 0) / near.length];
    return { count: found.length, width: image.width, height: image.height, centre, box };
  }, [png, colours]);
}

/** The `motif` binary the browser build made (scripts/test-browser.sh builds it). */
export function motifBinary() {
  return join(process.env.CARGO_TARGET_DIR ?? join(ROOT, 'target'), 'release', 'motif');
}

/** Motif's own FK of a clip, read from its CSV export: `{ times, positions }`, positions per frame
 * as [x, y, z] per joint in metres and Y up. */
export function readPositionsCsv(text) {
  const rows = text.trim().split('\n').slice(1).map((line) => line.split(',').map(Number));
  return {
    times: rows.map((r) => r[1]),
    positions: rows.map((r) => Array.from({ length: (r.length - 2) / 3 }, (_, j) => r.slice(2 + 3 * j, 5 + 3 * j))),
  };
}

/** Frames worth looking at in a clip of `count`: the first two, one past the start, the middle, the last. */
export function sampleFrames(count) {
  return [...new Set([0, 1, 17, Math.floor((count - 1) / 2), count - 1].map((f) => Math.min(f, count - 1)))];
}

const THREE_ORIGIN = 'http://three.test';

/** three.js as an app uses it: loads `glb` with GLTFLoader (played by an AnimationMixer) and `bvh`
 * with BVHLoader (its tracks evaluated at each key), in `browser`; returns the world joint
 * positions of each at `frames` (BVH: in the file's units and axes), joints in file order. */
export async function threePositions(browser, { glb, bvh, frames }) {
  const context = await browser.newContext();
  const page = await context.newPage();
  const files = { '/clip.glb': glb, '/clip.bvh': bvh };
  const importmap = { imports: { three: '/three/build/three.module.js', 'three/addons/': '/three/examples/jsm/' } };
  await page.route(`${THREE_ORIGIN}/**`, (route) => {
    const path = new URL(route.request().url()).pathname;
    if (path === '/') {
      const html = `<!doctype html><script type="importmap">${JSON.stringify(importmap)}</script>`;
      return route.fulfill({ contentType: 'text/html', body: html });
    }
    if (path.startsWith('/three/')) {
      return route.fulfill({ contentType: 'text/javascript', path: join(ROOT, 'node_modules', path) });
    }
    return files[path] ? route.fulfill({ path: files[path] }) : route.fulfill({ status: 404 });
  });
  await page.goto(`${THREE_ORIGIN}/`);
  try {
    return await page.evaluate(async (frames) => {
      const THREE = await import('three');
      const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
      const { BVHLoader } = await import('three/addons/loaders/BVHLoader.js');
      const at = (objects, root) => {
        root.updateMatrixWorld(true);
        return objects.map((o) => o.getWorldPosition(new THREE.Vector3()).toArray());
      };

      const gltf = await new GLTFLoader().loadAsync('/clip.glb');
      // Nodes in file order (the joints'), whatever names three.js gave them.
      const nodes = await gltf.parser.getDependencies('node');
      const mixer = new THREE.AnimationMixer(gltf.scene);
      const clip = gltf.animations[0];
      const action = mixer.clipAction(clip).setLoop(THREE.LoopOnce, 1);
      action.clampWhenFinished = true;
      action.play();
      const glb = frames.map((f) => {
        mixer.setTime(clip.tracks[0].times[f]);
        return at(nodes, gltf.scene);
      });

      // Each track by hand: three.js' track names cannot hold the dots some joint names have.
      const loaded = await new BVHLoader().loadAsync('/clip.bvh');
      // Motif's points: the joints, then the End Sites in their joints' order (three.js' depth-first order).
      const end = (b) => b.name === 'ENDSITE';
      const bones = [...loaded.skeleton.bones.filter((b) => !end(b)), ...loaded.skeleton.bones.filter(end)];
      const byName = new Map(bones.filter((b) => !end(b)).map((b) => [b.name, b]));
      const tracks = loaded.clip.tracks.map((t) => {
        const dot = t.name.lastIndexOf('.');
        return { track: t, bone: byName.get(t.name.slice(0, dot)), property: t.name.slice(dot + 1), interpolant: t.createInterpolant() };
      });
      const bvh = frames.map((f) => {
        for (const { track, bone, property, interpolant } of tracks) {
          if (bone) bone[property].fromArray(interpolant.evaluate(track.times[f]));
        }
        return at(bones, loaded.skeleton.bones[0]);
      });
      return { glb, bvh, joints: { glb: nodes.length, bvh: bones.length } };
    }, frames);
  } finally {
    await context.close();
  }
}

/** The largest distance between `got` and `want` ([frame][joint][xyz]), after `map` on `got`. */
export function maxDistance(got, want, map = (p) => p) {
  let worst = 0;
  got.forEach((frame, f) => frame.forEach((p, j) => {
    const q = map(p);
    worst = Math.max(worst, Math.hypot(q[0] - want[f][j][0], q[1] - want[f][j][1], q[2] - want[f][j][2]));
  }));
  return worst;
}

const METRES = { m: 1, dm: 0.1, cm: 0.01, mm: 0.001, in: 0.0254 };

/** Runs `motif export INPUT -o OUTPUT`; returns how it converted: metres per unit, whether the clip
 * was Z up, and the skeleton's height in metres (from the line it prints). */
export function motifExport(input, output) {
  const out = execFileSync(motifBinary(), ['export', input, '-o', output], { encoding: 'utf8' });
  const match = out.match(/, (\w+) (?:given|guessed from the height) \(([\d.]+) units tall\), ([XYZ]) up/);
  if (!match) return null;
  const metres = METRES[match[1]];
  return { metres, zUp: match[3] === 'Z', height: Number(match[2]) * metres };
}

/** three.js' world joint and End Site positions of `glb` and `bvh` against Motif's FK in `csv` at
 * a few frames, in heights of `conversion` (from `motifExport`): `{ glb, bvh, frames, joints }`,
 * `joints` counting the End Sites too. */
export async function threeErrors(browser, { glb, bvh, csv }, conversion) {
  const fk = readPositionsCsv(readFileSync(csv, 'utf8'));
  const frames = sampleFrames(fk.positions.length);
  const seen = await threePositions(browser, { glb, bvh, frames });
  const want = frames.map((f) => fk.positions[f]);
  const joints = want[0].length;
  if (seen.joints.glb !== joints || seen.joints.bvh !== joints) {
    throw new Error(`three.js found ${seen.joints.glb} glTF nodes and ${seen.joints.bvh} BVH bones, Motif ${joints} joints and End Sites`);
  }
  const { metres, zUp, height } = conversion;
  // The file's units and axes to glTF's, as Motif converts them: Z up turned −90° about X.
  const toGltf = ([x, y, z]) => (zUp ? [x * metres, z * metres, -y * metres] : [x * metres, y * metres, z * metres]);
  return { glb: maxDistance(seen.glb, want) / height, bvh: maxDistance(seen.bvh, want, toGltf) / height, frames, joints };
}

/** Drags on `selector` from `from` to `to` (shares of its width), at mid-height. */
export async function drag(page, selector, from, to) {
  const box = await page.locator(selector).boundingBox();
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + box.width * from, y);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * to, y, { steps: 8 });
  await page.mouse.up();
}

export const selection = (page) => page.$eval('#timeline', (t) => (t.dataset.start === undefined ? null
  : { start: Number(t.dataset.start), end: Number(t.dataset.end), frames: Number(t.dataset.frames) }));
