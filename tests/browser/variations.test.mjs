// One tiny training on a real clip (from a ?clip= link, so results can be shared), then: the
// Variations crowd (N figures drawn, a click on one makes it the result, whose share link
// reproduces it), and the Compare table's GAN row.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import {
  CLIP, download, figurePixels, haveShared, inspectFrames, openPage, responsiveness, screenshot, span, trainedOnSharedClip,
  viewerCells,
} from './common.mjs';

const FRAMES = 90;
const FIRST_SEED = 20;
const skip = !haveShared && `../shared/bvh/${CLIP} absent: skipped`;

let srv, browser, page;
before(async () => {
  if (!skip) ({ srv, browser, page } = await trainedOnSharedClip(FRAMES));
});
after(async () => { await browser?.close(); await srv?.close(); });

test('Variations draws N figures with their scores; a click on one makes it the result, shared by its seed', { skip }, async () => {
  assert.equal(await page.inputValue('#variation-count'), '9', 'nine by default');
  await page.fill('#seed', String(FIRST_SEED));
  if ((await page.textContent('#play')) === 'Pause') await page.click('#play'); // one pose to count figures on
  await page.waitForFunction(() => document.querySelector('#play').textContent === 'Play');
  const crowd = await span(page, async () => {
    await page.click('#variations');
    await page.waitForFunction(() => document.querySelectorAll('#variation-list .variation').length > 0, null, { timeout: 120_000 });
  }, { trace: true });
  const seeds = await page.$$eval('#variation-list .variation', (cards) => cards.map((c) => Number(c.dataset.seed)));
  assert.deepEqual(seeds, Array.from({ length: 9 }, (_, k) => FIRST_SEED + k), 'nine consecutive seeds');
  for (const text of await page.$$eval('#variation-list .variation', (cards) => cards.map((c) => c.textContent))) {
    assert.match(text, /^seed \d+ div \d+\.\d+ skate \d+\.\d+ cov \d+\.\d%$/, text);
  }
  const perThousand = Number(await page.getAttribute('#variations-info', 'data-ms-per-thousand'));
  const r = await responsiveness(page, crowd);
  console.log(`variations: 9 × ${FRAMES} frames in ${(crowd.end - crowd.start).toFixed(0)} ms (worker, scoring included); ` +
    `${perThousand.toFixed(1)} ms per variation per 1 000 frames (generation); main thread: most CPU in one task ` +
    `${r.longestCpu.toFixed(1)} ms, long tasks (≥ 50 ms wall) ${r.longTasks}, longest ${r.longestWall.toFixed(0)} ms`);
  assert.ok(perThousand > 0);
  // As in train.test.mjs: the page's own work per task is what it controls; on two busy cores
  // wall time also counts waiting for one.
  assert.ok(r.tasks > 0, 'the trace holds the main thread\'s tasks');
  // The crowd's arrival parses all N results and their FK in one task (42–55 ms measured for nine
  // here): under 100 ms the page still answers within a frame or six; splitting it is open.
  assert.ok(r.longestCpu < 100, `a main-thread task used ${r.longestCpu} ms of CPU during variations`);

  // The original and nine variations, one figure each, side by side.
  await page.waitForTimeout(200); // the next animation frame draws the crowd
  const counts = await figurePixels(page, 10);
  await screenshot(page, 'variations');
  assert.ok(counts.every((n) => n > 20), `a figure in each of the 10 viewports: ${counts}`);

  // A click on the fourth figure (the third variation) makes it the result.
  const cell = (await viewerCells(page, 10))[3];
  await page.mouse.click(cell.x + cell.width / 2, cell.y + cell.height / 2);
  const picked = FIRST_SEED + 2;
  await page.waitForFunction((s) => document.querySelector('#result-info')?.textContent.includes(`seed ${s},`), picked);
  assert.equal(await page.getAttribute(`#variation-list .variation[data-seed="${picked}"]`, 'aria-pressed'), 'true');
  assert.equal(await page.inputValue('#seed'), String(picked));
  const first = await download(page, 'variation-picked.bvh');
  assert.equal(first.suggested, `pybvh_bvh_example_mixed_orders-${FRAMES}f-seed${picked}.bvh`);
  assert.equal(inspectFrames(first.path), FRAMES);
  await page.click('#share');
  const link = await page.inputValue('#share-link');
  assert.match(link, new RegExp(`seed=${picked}(&|$)`));
  await screenshot(page, 'variation-picked');

  // The link trains again and generates that seed: the same file as the variation picked.
  const again = await openPage(browser, link);
  await again.waitForFunction(() => document.querySelector('#train-state')?.dataset.state === 'trained', null, { timeout: 240_000 });
  await again.waitForFunction((s) => document.querySelector('#result-info')?.textContent.includes(`seed ${s},`), picked);
  const second = await download(again, 'variation-shared.bvh');
  assert.ok(readFileSync(first.path).equals(readFileSync(second.path)), 'the shared link reproduces the picked variation');
  await again.close();
  assert.deepEqual(page.errors, []);
});

test('Compare gains the GAN row once a model is trained: every method, same clip and length', { skip }, async () => {
  await page.click('#compare');
  await page.waitForSelector('#compare-table', { timeout: 120_000 });
  const rows = await page.$$eval('#compare-table tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  assert.equal(rows.length, 5, `four methods and the GAN: ${rows.map((r) => r[0])}`);
  const gan = rows.at(-1);
  assert.equal(gan[0], 'Pyramid GAN (Motif)');
  assert.match(gan[2], /^\d+\.\d%$/, `the GAN's coverage: ${gan}`);
  assert.match(await page.textContent('#compare-panel h2'), new RegExp(`Compare: ${FRAMES} frames`));
  const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
  const text = await (await csv.createReadStream()).toArray().then((chunks) => Buffer.concat(chunks).toString());
  const gans = text.trim().split('\n').filter((l) => l.startsWith('gan,'));
  assert.equal(gans.length, 1);
  assert.equal(gans[0].split(',')[1], String(FRAMES), 'the GAN row has the same length');
  await screenshot(page, 'compare-gan');
  assert.deepEqual(page.errors, []);
});
