// Drop a real clip, resize it with the tiny test preset on WebGPU (SwiftShader) and on the CPU
// path, download the result and read it back with `motif inspect`; then check that the share link
// reproduces the same file.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import {
  CLIP, haveShared, launch, openPage, screenshot, servers, dropFile, readShared, train, download, generate, inspectFrames,
  longTasks,
} from './common.mjs';

const TARGET = 110;
let srv;
before(async () => { srv = await servers(); });
after(async () => { await srv?.close(); });

for (const webgpu of [true, false]) {
  const name = webgpu ? 'webgpu' : 'cpu';
  test(`drop, train, generate and download (${name})`, { skip: !haveShared && `../shared/bvh/${CLIP} absent: skipped` }, async () => {
    const browser = await launch({ webgpu });
    try {
      const page = await openPage(browser, srv.app + '/');
      await dropFile(page, CLIP, readShared(CLIP));
      await page.waitForFunction((clip) => document.querySelector('#source').textContent.includes(clip), CLIP);
      await page.waitForFunction(() => !document.querySelector('#device').textContent.startsWith('Starting'), null, { timeout: 60_000 });
      const device = await page.textContent('#device');
      console.log(`${name}: device line: ${device}`);
      if (webgpu) assert.match(device, /^WebGPU: /, 'SwiftShader adapter found');
      else assert.match(device, /CPU/, 'no WebGPU: the CPU path says so');
      const window = await train(page, TARGET);
      const tasks = await longTasks(page, window);
      const longest = Math.max(0, ...tasks.map((t) => t.duration));
      console.log(`${name}: training took ${((window.end - window.start) / 1000).toFixed(1)} s; main-thread long tasks (> 50 ms) during it: ${tasks.length}, longest ${longest.toFixed(0)} ms`);
      await screenshot(page, `trained-${name}`);
      // Training runs in a worker. On SwiftShader under CPU contention, frames of the page itself
      // still stretch past 50 ms (the figure above is reported); a freeze of a second fails.
      assert.ok(longest < 1000, `the page froze for ${longest} ms during training`);
      await generate(page, 5);
      const { path, suggested } = await download(page, `result-${name}.bvh`);
      assert.equal(suggested, 'pybvh_bvh_example_mixed_orders-110f-seed5.bvh');
      assert.equal(inspectFrames(path), TARGET, 'downloaded BVH has the target frame count');
      await screenshot(page, `result-${name}`);
      assert.deepEqual(page.errors, []);
    } finally {
      await browser.close();
    }
  });
}

test('a share link reproduces the same downloaded file', { skip: !haveShared && `../shared/bvh/${CLIP} absent: skipped` }, async () => {
  const browser = await launch({ webgpu: true });
  try {
    const clipUrl = `${srv.app}/bvh/${CLIP}`;
    const page = await openPage(browser, `${srv.app}/?clip=${encodeURIComponent(clipUrl)}`);
    await page.waitForFunction((clip) => document.querySelector('#source').textContent.includes(clip), CLIP);
    await train(page, 90);
    await generate(page, 7);
    const first = await download(page, 'share-first.bvh');
    await page.click('#share');
    const link = await page.inputValue('#share-link');
    assert.match(link, /clip=/);
    assert.match(link, /seed=7/);

    const again = await openPage(browser, link);
    await again.waitForFunction(() => document.querySelector('#train-state')?.dataset.state === 'trained', null, { timeout: 240_000 });
    await again.waitForFunction(() => document.querySelector('#result-info')?.textContent.includes('seed 7,'));
    const second = await download(again, 'share-second.bvh');
    assert.equal(second.suggested, first.suggested);
    assert.ok(readFileSync(first.path).equals(readFileSync(second.path)), 'same bytes');
    await screenshot(again, 'share-link');
  } finally {
    await browser.close();
  }
});
