// Locked segments and loops in the app: a range of the original added in the result panel is
// drawn on the timeline and kept verbatim in the result (where the engine places it, or at the
// time "at" names), the Loop switch closes the result's loop, tiled or in place (checked on the
// downloaded files with `motif eval` and `motif export`), "Keep the ends" locks both ends of the
// clip, and a bad range is a sentence.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  CLIP, SHARED_BVH, haveShared, launch, openPage, screenshot, servers, dropFile, readShared, train, generate, download, motifBinary,
  drag, selection, readPositionsCsv,
} from './common.mjs';

const skip = !haveShared && `../shared/bvh/${CLIP} absent: skipped`;

let srv, browser;
before(async () => { srv = await servers(); browser = await launch({ webgpu: false }); });
after(async () => { await browser?.close(); await srv?.close(); });

async function addLock(page, from, to, at = '') {
  await page.fill('#lock-start', String(from));
  await page.fill('#lock-end', String(to));
  await page.fill('#lock-at', String(at));
  await page.click('#add-lock');
}

/** `motif eval` of a downloaded result against the clip with `flags` (--lock, --loop…): the
 * locked frames' largest error, asserted under 1e-4 rad, and every seam's change asserted at most
 * the original's largest. Returns the report. */
function evalSeams(path, flags) {
  const report = execFileSync(motifBinary(), ['eval', join(SHARED_BVH, CLIP), path, ...flags], { encoding: 'utf8' });
  const error = Number(report.match(/locked frames off by at most (\S+) rad/)[1]);
  assert.ok(error < 1e-4, `locked frames off by ${error} rad:\n${report}`);
  const largest = Number(report.match(/largest frame change: (\S+) rad/)[1]);
  for (const [, change] of report.matchAll(/change (\S+) rad \(/g)) {
    assert.ok(Number(change) <= largest, `a seam changes ${change} rad, above the original's largest ${largest}:\n${report}`);
  }
  return report;
}

/** The root's floor path of a BVH (through `motif export` to CSV, metres, Y up): the horizontal
 * gap between the frame its last step would lead to and its first frame, and its largest step. */
function rootLoopGap(path) {
  const csv = path.replace(/\.bvh$/, '.csv');
  execFileSync(motifBinary(), ['export', path, '-o', csv]);
  const root = readPositionsCsv(readFileSync(csv, 'utf8')).positions.map((frame) => frame[0]);
  const [first, before, last] = [root[0], root[root.length - 2], root[root.length - 1]];
  const floor = (a, b) => Math.hypot(a[0] - b[0], a[2] - b[2]);
  const next = last.map((v, i) => 2 * v - before[i]);
  const steps = root.slice(1).map((p, i) => floor(p, root[i]));
  return { gap: floor(next, first), travel: floor(last, first), step: Math.max(...steps) };
}

test('a locked range and the loop switch shape the generated result', { skip }, async () => {
  const page = await openPage(browser, srv.app + '/');
  await dropFile(page, CLIP, readShared(CLIP));
  await page.waitForFunction((name) => document.querySelector('#source').textContent.includes(name), CLIP);
  await train(page, 110); // the clip: 75 frames, 2.47 s at 30 fps

  await addLock(page, 2, 9);
  assert.match(await page.textContent('#lock-error'), /9 s is past the clip's end \(2\.50 s\)/);
  await addLock(page, 0.5, 1.2);
  await addLock(page, 1, 2);
  assert.match(await page.textContent('#lock-error'), /overlaps the lock 0\.5 s to 1\.2 s/);
  assert.equal(await page.$$eval('#lock-list li', (items) => items.length), 1);
  assert.equal(await page.$$eval('#lock-strip .lock-mark', (marks) => marks.length), 1, 'the lock is drawn on the timeline');
  await page.check('#loop-result');
  await generate(page, 5);
  await screenshot(page, 'locks-loop');

  const { path } = await download(page, 'locks-loop.bvh');
  const report = evalSeams(path, ['--lock', '0.5s:1.2s', '--loop']);
  assert.match(report, /into lock +at frame \d+/);
  assert.match(report, /loop +last → first/);
  const tiled = rootLoopGap(path);

  // "at" places the lock (1 s: frame 30 of the result at 30 fps), "in place" takes out the loop's
  // travel, as the CLI's --lock 0.5s:1.2s@1s --loop --in-place.
  await page.click('.remove-lock');
  await addLock(page, 0.5, 1.2, 1);
  assert.equal(await page.textContent('#lock-list li'), '0.50 s – 1.20 s at 1.00 s ×');
  assert.equal(await page.isEnabled('#loop-in-place'), true, 'in place goes with the loop');
  await page.check('#loop-in-place');
  await generate(page, 6);
  const placed = await download(page, 'locks-placed-in-place.bvh');
  const placedReport = evalSeams(placed.path, ['--lock', '0.5s:1.2s@30', '--loop', '--in-place']);
  assert.match(placedReport, /into lock +at frame 30\b/);
  const inPlace = rootLoopGap(placed.path);
  console.log(`root after the last step vs the first frame: tiled ${tiled.gap.toFixed(4)} m (travel ${tiled.travel.toFixed(4)} m), ` +
    `in place ${inPlace.gap.toFixed(4)} m (largest step ${inPlace.step.toFixed(4)} m)`);
  // The frame after the last lands on the first (within the BVH text's precision): no travel left.
  assert.ok(inPlace.gap < 1e-3, `in place, the root's next step lands ${inPlace.gap} m from its start:\n${placedReport}`);
  await page.uncheck('#loop-result');
  assert.equal(await page.isEnabled('#loop-in-place'), false, 'no loop, no in place');

  await page.click('.remove-lock');
  assert.equal(await page.$('#lock-strip'), null, 'removed from the timeline too');

  // A range dragged on the timeline becomes a lock in one click, in the clip's seconds.
  assert.equal(await page.$('#lock-selection'), null, 'nothing selected: no button');
  await drag(page, '#timeline', 0.2, 0.6);
  const { start, end } = await selection(page);
  await page.click('#lock-selection');
  const shown = (frame) => (frame * 0.033333).toFixed(2);
  assert.equal(await page.textContent('#lock-list li'), `${shown(start)} s – ${shown(end)} s ×`);
  await page.click('.remove-lock');

  // "Keep the ends" locks the clip's first and last second, up to its last frame, at the result's
  // start and end, as the CLI's --keep-ends 1s: the 110-frame result closes on frames 45–74.
  await page.click('#keep-ends');
  const listed = await page.$$eval('#lock-list li', (items) => items.map((item) => item.textContent));
  assert.deepEqual(listed, ['0.00 s – 1.00 s ×', '1.50 s – 2.50 s ×']);
  await generate(page, 7);
  const ends = await download(page, 'locks-kept-ends.bvh');
  const endsReport = evalSeams(ends.path, ['--keep-ends', '1s']);
  assert.match(endsReport, /out of lock +at frame 30\b/);
  assert.match(endsReport, /into lock +at frame 80\b/);
  assert.deepEqual(page.errors, []);
});
