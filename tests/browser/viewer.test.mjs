// The demo plays, a bad file is refused with its line while the previous clip stays, and a
// ?clip= link to a host without CORS is explained.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  CLIP, ROOT, colourPixels, haveShared, launch, openPage, screenshot, servers, dropFile, readShared, longTasks,
} from './common.mjs';

let srv, browser;
before(async () => { srv = await servers(); browser = await launch({ webgpu: false }); });
after(async () => { await browser?.close(); await srv?.close(); });

test('the demo clip plays on first visit', async () => {
  const page = await openPage(browser, srv.app + '/');
  assert.match(await page.textContent('#source'), /demo/);
  const canvas = page.locator('#viewer');
  const a = await canvas.screenshot();
  await page.waitForTimeout(500);
  const b = await canvas.screenshot();
  assert.ok(!a.equals(b), 'canvas pixels change while playing');
  const readout = await page.textContent('#readout');
  assert.match(readout, /frame \d+ \/ \d+/);
  await page.keyboard.press(' ');
  await page.waitForFunction(() => document.querySelector('#play').textContent === 'Play'); // space paused it
  const paused = await page.textContent('#readout');
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction((before) => document.querySelector('#readout').textContent !== before, paused);
  const ready = await page.evaluate(() => window.motifReady);
  console.log(`time to interactive (demo on screen): ${ready.toFixed(0)} ms`);
  await screenshot(page, 'demo');
  assert.deepEqual(page.errors, []);
});

test('a malformed file shows the line-numbered message and the previous clip stays', async () => {
  const page = await openPage(browser, srv.app + '/');
  const summary = await page.textContent('#clip');
  await dropFile(page, 'broken.bvh', 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 zero\n}\n');
  await page.waitForSelector('#error');
  const error = await page.textContent('#error');
  assert.match(error, /broken\.bvh: line 4/);
  assert.match(await page.textContent('#source'), /demo/, 'the demo is still the loaded clip');
  assert.equal(await page.textContent('#clip'), summary);
  await screenshot(page, 'malformed');
});

test('a Latin-1 file loads with a warning naming its line, and a binary file is not a BVH file', async () => {
  // The demo clip with its root renamed in Latin-1 (é is the single byte 0xe9), as 8-bit
  // exporters write names: invalid UTF-8, which File.text() would have turned into U+FFFD.
  const demo = readFileSync(join(ROOT, 'www/demo.bvh'));
  const at = demo.indexOf('ROOT Hips') + 'ROOT '.length;
  const latin1 = Buffer.concat([demo.subarray(0, at), Buffer.from('Hanche_\xe9', 'latin1'), demo.subarray(at + 'Hips'.length)]);
  const line = demo.subarray(0, at).toString().split('\n').length;
  const page = await openPage(browser, srv.app + '/');
  await dropFile(page, 'latin1.bvh', latin1);
  await page.waitForFunction(() => document.querySelector('#source').textContent.includes('latin1.bvh'));
  assert.equal(await page.$('#error'), null);
  assert.match(await page.textContent('#clip .summary'), /rootHanche_é/);
  assert.match(await page.textContent('#clip .warnings'), new RegExp(`^line ${line}: not UTF-8: read as Latin-1`));
  await screenshot(page, 'latin1');

  await dropFile(page, 'model.bin', Buffer.from([0x4d, 0x4f, 0x54, 0x49, 0x46, 0, 0, 1, 2, 3]));
  await page.waitForSelector('#error');
  assert.equal(await page.textContent('#error'), 'file model.bin: line 1: not a BVH file (binary data: byte 0x00 at offset 5)');
  assert.match(await page.textContent('#source'), /latin1\.bvh/, 'the Latin-1 clip is still the loaded one');
  assert.deepEqual(page.errors, []);
});

test('a ?clip= link to a host without CORS explains the failure', async () => {
  const url = srv.foreign + '/bvh/x.bvh';
  const page = await openPage(browser, `${srv.app}/?clip=${encodeURIComponent(url)}`);
  assert.match(await page.textContent('#error'), /CORS/);
  assert.match(await page.textContent('#error'), new RegExp(url.replace(/[.]/g, '[.]')));
  await screenshot(page, 'cors-error');
});

test('compare runs every method at the target length and exports CSV', async () => {
  const page = await openPage(browser, srv.app + '/');
  await page.selectOption('#length-unit', 'frames');
  await page.fill('#length-value', '300');
  const start = await page.evaluate(() => performance.now());
  await page.click('#compare');
  await page.waitForSelector('#compare-table', { timeout: 120_000 });
  const end = await page.evaluate(() => performance.now());
  const long = (await longTasks(page, { start, end })).length;
  console.log(`compare at 300 frames: ${(end - start).toFixed(0)} ms in the engine worker; main-thread long tasks meanwhile: ${long}`);
  const rows = await page.$$eval('#compare-table tbody tr', (trs) => trs.map((tr) => tr.cells[0].textContent));
  assert.equal(rows.length, 4, `one row per method: ${rows}`);
  const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
  assert.equal(csv.suggestedFilename(), 'demo-300f-compare.csv');
  const text = await (await csv.createReadStream()).toArray().then((chunks) => Buffer.concat(chunks).toString());
  const lines = text.trim().split('\n');
  assert.match(lines[0], /^method,frames,wall_ms,coverage,/);
  assert.equal(lines.length, 5);
  assert.ok(lines.slice(1).every((l) => l.split(',')[1] === '300'));
  await screenshot(page, 'compare');
});

test('a Z-up clip is drawn standing: its figure is taller than wide', { skip: !haveShared && `../shared/bvh/${CLIP} absent: skipped` }, async () => {
  const page = await openPage(browser, srv.app + '/');
  await dropFile(page, CLIP, readShared(CLIP)); // Z-up
  await page.waitForFunction((name) => document.querySelector('#source').textContent.includes(name), CLIP);
  await page.keyboard.press(' '); // pause: one pose
  await page.waitForFunction(() => document.querySelector('#play').textContent === 'Play');
  const png = (await page.locator('#viewer').screenshot()).toString('base64');
  // The bounding box of the first track's colour (light or dark theme), read back from the pixels.
  const { box: [x0, y0, x1, y1] = [0, 0, -1, -1] } = await colourPixels(page, png, [[0x2f, 0x6f, 0xde], [0x6b, 0x9c, 0xff]]);
  const box = { width: x1 - x0, height: y1 - y0 };
  await screenshot(page, 'z-up-standing');
  assert.ok(box.height > 0, 'the figure is drawn');
  assert.ok(box.height > box.width, `figure ${box.width} × ${box.height} px: lying down`);
  assert.deepEqual(page.errors, []);
});
