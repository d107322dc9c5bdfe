// Locked segments and loops in the app: a range of the original added in the result panel is
// drawn on the timeline and kept verbatim in the result, the Loop switch closes the result's loop
// (both checked on the downloaded file with `motif eval`), and a bad range is a sentence.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import {
  CLIP, SHARED_BVH, haveShared, launch, openPage, screenshot, servers, dropFile, readShared, train, generate, download, motifBinary,
  drag, selection,
} from './common.mjs';

const skip = !haveShared && `../shared/bvh/${CLIP} absent: skipped`;

let srv, browser;
before(async () => { srv = await servers(); browser = await launch({ webgpu: false }); });
after(async () => { await browser?.close(); await srv?.close(); });

async function addLock(page, from, to) {
  await page.fill('#lock-start', String(from));
  await page.fill('#lock-end', String(to));
  await page.click('#add-lock');
}

test('a locked range and the loop switch shape the generated result', { skip }, async () => {
  const page = await openPage(browser, srv.app + '/');
  await dropFile(page, CLIP, readShared(CLIP));
  await page.waitForFunction((name) => document.querySelector('#source').textContent.includes(name), CLIP);
  await train(page, 110); // the clip: 75 frames, 2.47 s at 30 fps

  await addLock(page, 2, 9);
  assert.match(await page.textContent('#lock-error'), /9 s is past the clip's end \(2\.47 s\)/);
  await addLock(page, 0.5, 1.2);
  await addLock(page, 1, 2);
  assert.match(await page.textContent('#lock-error'), /overlaps the lock 0\.5 s to 1\.2 s/);
  assert.equal(await page.$$eval('#lock-list li', (items) => items.length), 1);
  assert.equal(await page.$$eval('#lock-strip .lock-mark', (marks) => marks.length), 1, 'the lock is drawn on the timeline');
  await page.check('#loop-result');
  await generate(page, 5);
  await screenshot(page, 'locks-loop');

  const { path } = await download(page, 'locks-loop.bvh');
  const report = execFileSync(motifBinary(), ['eval', join(SHARED_BVH, CLIP), path, '--lock', '0.5s:1.2s', '--loop'], { encoding: 'utf8' });
  const error = Number(report.match(/locked frames off by at most (\S+) rad/)[1]);
  assert.ok(error < 1e-4, `locked frames off by ${error} rad:\n${report}`);
  assert.match(report, /into lock +at frame \d+/);
  assert.match(report, /loop +last → first/);
  const largest = Number(report.match(/largest frame change: (\S+) rad/)[1]);
  for (const [, change] of report.matchAll(/change (\S+) rad \(/g)) {
    assert.ok(Number(change) <= largest, `a seam changes ${change} rad, above the original's largest ${largest}:\n${report}`);
  }

  await page.click('.remove-lock');
  assert.equal(await page.$('#lock-strip'), null, 'removed from the timeline too');

  // A range dragged on the timeline becomes a lock in one click, in the clip's seconds.
  assert.equal(await page.$('#lock-selection'), null, 'nothing selected: no button');
  await drag(page, '#timeline', 0.2, 0.6);
  const { start, end } = await selection(page);
  await page.click('#lock-selection');
  const shown = (frame) => (frame * 0.033333).toFixed(2);
  assert.equal(await page.textContent('#lock-list li'), `${shown(start)} s – ${shown(end)} s ×`);
  assert.deepEqual(page.errors, []);
});
