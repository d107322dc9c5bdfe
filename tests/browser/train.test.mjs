// Drop a real clip, resize it with the tiny test preset on WebGPU (SwiftShader) and on the CPU
// path, download the result and read it back with `motif inspect` (on WebGPU also as glTF and CSV,
// loaded in three.js); then check that the share link reproduces the same file.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  ARTIFACTS, CLIP, haveShared, launch, openPage, screenshot, servers, dropFile, readShared, train, download, generate,
  inspectFrames, motifExport, responsiveness, threeErrors,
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
      const span = await train(page, TARGET, { trace: true });
      const r = await responsiveness(page, span);
      console.log(`${name}: training took ${((span.end - span.start) / 1000).toFixed(1)} s while the clip played; ` +
        `main thread: ${r.tasks} tasks, most CPU in one ${r.longestCpu.toFixed(1)} ms; long tasks (≥ 50 ms wall) ${r.longTasks}, longest ${r.longestWall.toFixed(0)} ms`);
      await screenshot(page, `trained-${name}`);
      // The page's own work per task is what it controls. Wall time also counts waiting for a
      // core: on two cores, SwiftShader's CPU-bound GPU process and the training worker can keep
      // the main thread off the CPU for tens of ms (over a second when other builds share the
      // cores), so wall time only fails on a real freeze: training on the main thread takes seconds.
      assert.ok(r.tasks > 0, 'the trace holds the main thread\'s tasks');
      assert.ok(r.longestCpu < 50, `a main-thread task used ${r.longestCpu} ms of CPU during training`);
      assert.ok(r.longestWall < 3000, `the page froze for ${r.longestWall} ms during training`);
      await generate(page, 5);
      const { path, suggested } = await download(page, `result-${name}.bvh`);
      assert.equal(suggested, 'pybvh_bvh_example_mixed_orders-110f-seed5.bvh');
      assert.equal(inspectFrames(path), TARGET, 'downloaded BVH has the target frame count');
      if (webgpu) {
        // The format menu: the same result as glTF and CSV; three.js loads the .glb and the BVH.
        await page.selectOption('#download-format', 'glb');
        const glb = await download(page, `result-${name}.glb`);
        assert.equal(glb.suggested, 'pybvh_bvh_example_mixed_orders-110f-seed5.glb');
        await page.selectOption('#download-format', 'csv');
        const csv = await download(page, `result-${name}.csv`);
        const conversion = motifExport(path, join(ARTIFACTS, `result-${name}-cli.glb`));
        const e = await threeErrors(browser, { glb: glb.path, bvh: path, csv: csv.path }, conversion);
        console.log(`${name}: the app's result in three.js vs its CSV (Motif FK): GLTFLoader ${e.glb.toExponential(2)}, ` +
          `BVHLoader ${e.bvh.toExponential(2)} × height`);
        assert.ok(e.glb <= 1e-3 && e.bvh <= 1e-3, `three.js joints off by ${e.glb} (glTF), ${e.bvh} (BVH) heights`);
      }
      await screenshot(page, `result-${name}`);
      assert.deepEqual(page.errors, []);
    } finally {
      await browser.close();
    }
  });
}

test('when the GPU process crashes mid-training, training goes on on the CPU', { skip: !haveShared && `../shared/bvh/${CLIP} absent: skipped` }, async () => {
  const browser = await launch({ webgpu: true });
  try {
    const page = await openPage(browser, srv.app + '/');
    await dropFile(page, CLIP, readShared(CLIP));
    await page.waitForFunction((clip) => document.querySelector('#source').textContent.includes(clip), CLIP);
    // A real device loss: Chromium's GPU process goes away, and every WebGPU device with it.
    const crash = async () => {
      await page.waitForFunction(() => document.querySelector('#progress')?.value > 0.05, null, { timeout: 120_000 });
      const cdp = await browser.newBrowserCDPSession();
      await cdp.send('Browser.crashGpuProcess');
    };
    await train(page, TARGET, { during: crash });
    assert.match(await page.textContent('#device'), /^CPU .*GPU device was lost/);
    assert.match(await page.textContent('#train-state'), /GPU was lost during level \d+ .*training went on on the CPU/);
    await generate(page, 3);
    const { path } = await download(page, 'result-gpu-lost.bvh');
    assert.equal(inspectFrames(path), TARGET, 'the CPU finished the model and generated the target length');
    await screenshot(page, 'gpu-lost');
  } finally {
    await browser.close();
  }
});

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
