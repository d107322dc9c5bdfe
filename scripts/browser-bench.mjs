// Training speed in the browser against native: trains a preset on the page's demo clip (or
// `clip=NAME` of ../shared/bvh) in Debian's Chromium on WebGPU (SwiftShader here, the machine's
// GPU elsewhere) and on the CPU path (burn's CPU backend in wasm, one thread), then the same with
// the native `motif` on one core, and prints each run's wall time and iterations/s per level, read
// off the page's progress line. With `profile=1` it also samples the engine worker's CPU time
// while it trains (V8's profiler, through the DevTools protocol), prints the functions that take
// the most of it, and writes each device's profile to test-artifacts/ for DevTools to open.
//
//   node scripts/browser-bench.mjs [preset=fast] [clip=NAME] [devices=webgpu,cpu] [dist=dist] [profile=1] [seconds=S]
//
// `seconds=S` stops each browser run after S seconds of training and reports the levels it
// reached (the last one up to its last reading), for a device too slow to train a whole preset
// in a bench's time: SwiftShader takes tens of minutes over a 30 s clip. Native then runs whole.
//
// Needs a build in dist/ and the native `motif` (scripts/test-browser.sh build makes both).
import { execFileSync } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { ARTIFACTS, ROOT, SHARED_BVH, launch, motifBinary, openPage, servers, sharedClipLink } from '../tests/browser/common.mjs';

const args = Object.fromEntries(process.argv.slice(2).map((a) => a.split('=')));
const preset = args.preset ?? 'fast';
const devices = (args.devices ?? 'webgpu,cpu').split(',');
const clipPath = args.clip ? join(SHARED_BVH, args.clip) : join(ROOT, 'www/demo.bvh');

/** Trains on one device; returns the device line, the wall seconds and each level's iterations/s. */
async function inBrowser(srv, webgpu) {
  const browser = await launch({ webgpu });
  try {
    const page = await openPage(browser, args.clip ? sharedClipLink(srv, args.clip) : `${srv.app}/`);
    await page.selectOption('#preset', preset);
    await page.waitForFunction(() => !document.querySelector('#train').disabled, null, { timeout: 120_000 });
    const device = await page.textContent('#device');
    // The progress line ("level 2 of 7, iteration 40 / 100, …"), sampled in the page so that
    // the samples' times are the page's own.
    await page.evaluate(() => {
      window.__progress = [];
      new MutationObserver(() => {
        const text = document.querySelector('#progress-text')?.textContent;
        const m = text?.match(/^level (\d+) of \d+, iteration (\d+) \/ (\d+)/);
        if (m) window.__progress.push({ t: performance.now(), level: Number(m[1]), iteration: Number(m[2]), of: Number(m[3]) });
      }).observe(document.body, { subtree: true, childList: true, characterData: true });
    });
    const profiler = args.profile && (await workerProfiler(browser));
    const start = await page.evaluate(() => performance.now());
    await page.click('#train');
    const limit = args.seconds ? Number(args.seconds) * 1000 : 3_600_000;
    const trained = await page
      .waitForFunction(() => document.querySelector('#train-state')?.dataset.state === 'trained', null, { timeout: limit, polling: 500 })
      .then(() => true, (e) => {
        if (!args.seconds) throw e;
        return false;
      });
    const end = await page.evaluate(() => performance.now());
    const progress = await page.evaluate(() => window.__progress);
    const profile = await profiler?.stop();
    return { device, seconds: (end - start) / 1000, trained, levels: rates(progress, trained ? end : null), profile };
  } finally {
    await browser.close();
  }
}

/** Starts V8's sampling profiler in the page's engine worker. Playwright gives no session for a
 * dedicated worker, so its messages go through the browser's session (Target.sendMessageToTarget). */
async function workerProfiler(browser) {
  const cdp = await browser.newBrowserCDPSession();
  const { targetInfos } = await cdp.send('Target.getTargets');
  const worker = targetInfos.find((t) => t.type === 'worker' && t.url.endsWith('/worker.js'));
  if (!worker) throw new Error('no engine worker to profile');
  const { sessionId } = await cdp.send('Target.attachToTarget', { targetId: worker.targetId, flatten: false });
  const answers = new Map();
  cdp.on('Target.receivedMessageFromTarget', (event) => {
    const message = JSON.parse(event.message);
    answers.get(message.id)?.(message);
  });
  let last = 0;
  const send = (method, params = {}) =>
    new Promise((done, fail) => {
      const id = ++last;
      answers.set(id, (m) => (m.error ? fail(new Error(`${method}: ${m.error.message}`)) : done(m.result)));
      cdp.send('Target.sendMessageToTarget', { sessionId, message: JSON.stringify({ id, method, params }) });
    });
  await send('Profiler.enable');
  await send('Profiler.setSamplingInterval', { interval: 500 });
  await send('Profiler.start');
  return { stop: async () => (await send('Profiler.stop')).profile };
}

/** The functions with the most self time in a V8 CPU profile: [name, share of all samples]. */
function heaviest(profile, count) {
  const nodes = new Map(profile.nodes.map((n) => [n.id, n]));
  const self = new Map();
  let total = 0;
  profile.samples.forEach((id, i) => {
    const time = profile.timeDeltas[i + 1] ?? 0;
    const name = nodes.get(id).callFrame.functionName || '(anonymous)';
    self.set(name, (self.get(name) ?? 0) + time);
    total += time;
  });
  return [...self].sort((a, b) => b[1] - a[1]).slice(0, count).map(([name, time]) => [name, time / total]);
}

/** Iterations/s of each level from its first progress reading to the next level's first (the
 * last level's to `end`, so it includes the check of the samples and the first result; with no
 * `end`, a run cut short, to its own last reading). A retrain's readings, which start again at
 * level 1, are left out. */
function rates(progress, end) {
  const firsts = [];
  let latest;
  for (const p of progress) {
    const last = firsts.at(-1);
    if (last && p.level < last.level) break;
    if (!last || p.level > last.level) firsts.push(p);
    latest = p;
  }
  return firsts.map((first, k) => {
    const until = firsts[k + 1]?.t ?? end;
    if (until !== null) return { level: first.level, rate: ((first.of - first.iteration) * 1000) / (until - first.t) };
    return { level: first.level, rate: ((latest.iteration - first.iteration) * 1000) / (latest.t - first.t) };
  });
}

function native() {
  const out = join(ARTIFACTS, 'browser-bench.bvh');
  const start = process.hrtime.bigint();
  execFileSync('taskset', ['-c', '0', motifBinary(), 'resize', clipPath, '--preset', preset, '--ratio', '1', '-o', out], {
    stdio: 'ignore',
  });
  return Number(process.hrtime.bigint() - start) / 1e9;
}

const srv = await servers({ dist: join(ROOT, args.dist ?? 'dist') });
try {
  console.log(`preset ${preset}, clip ${clipPath}`);
  const nativeSeconds = native();
  console.log(`native motif resize, one core: ${nativeSeconds.toFixed(1)} s`);
  for (const name of devices) {
    const r = await inBrowser(srv, name === 'webgpu');
    const perLevel = r.levels.map((l) => `${l.level}: ${l.rate.toFixed(1)}`).join(', ');
    const time = r.trained ? `${r.seconds.toFixed(1)} s, ${(r.seconds / nativeSeconds).toFixed(2)}× native` : `stopped after ${r.seconds.toFixed(0)} s`;
    console.log(`${name} (${r.device}): ${time}; it/s per level ${perLevel}`);
    if (r.profile) {
      const path = join(ARTIFACTS, `browser-bench-${name}.cpuprofile`);
      writeFileSync(path, JSON.stringify(r.profile));
      console.log(`  the engine worker's self time (${path}):`);
      // Rust symbols end in a hash (::h0123…); the name is enough.
      heaviest(r.profile, 15).forEach(([fn, share]) => console.log(`  ${(100 * share).toFixed(1).padStart(5)} %  ${fn.replace(/::h[0-9a-f]{16}$/, '')}`));
    }
  }
} finally {
  await srv.close();
}
