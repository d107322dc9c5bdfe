// One tiny training on a real clip, then the pyramid view: a table row per trained level (lengths
// growing coarse to fine, every level spanning the clip's duration), each level's reconstruction
// and sample drawn in the viewer beside the original, and the structure slider explained.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { CLIP, figurePixels, haveShared, readShared, screenshot, trainedOnSharedClip } from './common.mjs';

const skip = !haveShared && `../shared/bvh/${CLIP} absent: skipped`;

let srv, browser, page;
before(async () => {
  if (!skip) ({ srv, browser, page } = await trainedOnSharedClip(90));
});
after(async () => { await browser?.close(); await srv?.close(); });

test('the pyramid view lists every level and plays its reconstruction and sample', { skip }, async () => {
  const levels = Number(await page.getAttribute('#structure', 'max')) + 1;
  assert.ok(levels > 1, `a pyramid of ${levels} trained levels`);
  if ((await page.textContent('#play')) === 'Pause') await page.click('#play'); // one pose to count figures on
  await page.waitForFunction(() => document.querySelector('#play').textContent === 'Play');
  await page.click('#pyramid');
  await page.waitForSelector('#pyramid-table tbody tr', { timeout: 120_000 });

  const rows = await page.$$eval('#pyramid-table tbody tr', (trs) => trs.map((tr) => ({
    frames: Number(tr.dataset.frames), fps: Number(tr.dataset.fps), cells: [...tr.cells].map((c) => c.textContent),
  })));
  assert.equal(rows.length, levels, 'one row per trained level');
  rows.forEach((row, k) => {
    assert.equal(row.cells[0], String(k));
    assert.equal(row.cells[1], String(row.frames));
    assert.match(row.cells[3], /^\d+\.\d{3}$/, `level ${k}'s noise amplitude: ${row.cells}`);
  });
  for (let k = 1; k < rows.length; k++) {
    assert.ok(rows[k].frames > rows[k - 1].frames, `level ${k} is longer than the one below: ${rows.map((r) => r.frames)}`);
    assert.ok(rows[k].fps > rows[k - 1].fps, `and faster: ${rows.map((r) => r.fps)}`);
  }
  // Every level spans the clip: frames − 1 steps at its rate make the same duration, the clip's
  // (within one frame of the finest level, where a fast clip was brought down to 30 fps).
  const frameTime = Number(/Frame Time:\s*([\d.eE+-]+)/.exec(readShared(CLIP))[1]);
  const clipFrames = Number(/Frames:\s*(\d+)/.exec(readShared(CLIP))[1]);
  const durations = rows.map((r) => (r.frames - 1) / r.fps);
  for (const d of durations) assert.ok(Math.abs(d - durations[0]) < 1e-4, `each level's duration: ${durations}`);
  const finest = rows.at(-1);
  assert.ok(Math.abs(durations[0] - (clipFrames - 1) * frameTime) <= 1 / finest.fps, `${durations[0]} s for the clip`);

  // The original, then each level's reconstruction and its sample: one figure each.
  await page.waitForTimeout(200); // the next animation frame draws them
  const tracks = 1 + 2 * levels;
  const counts = await figurePixels(page, tracks);
  await screenshot(page, 'pyramid');
  assert.ok(counts.every((n) => n > 20), `a figure in each of the ${tracks} viewports: ${counts}`);
  assert.match(await page.textContent('#structure-explained'), /Structure k .* generates from level k/);

  await page.click('#close-pyramid');
  await page.waitForFunction(() => !document.querySelector('#pyramid-table'));
  assert.deepEqual(page.errors, []);
});
