// Trained models persist in the browser (IndexedDB) per clip: after a reload the page offers the
// clip's last model, which loads and generates the same result; where IndexedDB is blocked or
// full, a sentence says the model is not kept, and nothing fails.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { CLIP, download, generate, haveShared, launch, openPage, screenshot, servers, sharedClipLink, train } from './common.mjs';

const skip = !haveShared && `../shared/bvh/${CLIP} absent: skipped`;
let srv, browser, link;
before(async () => {
  if (skip) return;
  srv = await servers();
  browser = await launch({ webgpu: true });
  link = sharedClipLink(srv, CLIP);
});
after(async () => { await browser?.close(); await srv?.close(); });

const state = (page, wanted) =>
  page.waitForFunction((s) => document.querySelector('#kept-model')?.dataset.state === s, wanted, { timeout: 30_000 });

// The engine's worker, made to take 5 s longer to find its WebGPU adapter: what the page asks for
// meanwhile must wait for the device, not fail.
const slowAdapter = async (route) => {
  const response = await route.fetch();
  const delay = `const gpu = navigator.gpu, requestAdapter = gpu.requestAdapter.bind(gpu);
gpu.requestAdapter = async (options) => { await new Promise((done) => setTimeout(done, 5000)); return requestAdapter(options); };
`;
  await route.fulfill({ response, body: delay + (await response.text()) });
};

async function openClip(url, options) {
  const page = await openPage(browser, url, options);
  await page.waitForFunction((clip) => document.querySelector('#source').textContent.includes(clip), CLIP);
  return page;
}

test('a trained model is offered again after a reload, and loads to the same result, even before the engine has its device', { skip }, async () => {
  const page = await openClip(link);
  await train(page, 90);
  await state(page, 'kept');
  await generate(page, 5);
  const first = await download(page, 'kept-first.bvh');

  await page.route('**/worker.js', slowAdapter);
  await page.reload();
  await page.waitForFunction(() => window.motifReady !== undefined, null, { timeout: 60_000 });
  await state(page, 'offered');
  assert.match(await page.textContent('#kept-model'), /tiny preset, \d+ levels/);
  assert.equal(await page.getAttribute('#train-state', 'data-state'), 'idle', 'nothing trains on its own');
  await screenshot(page, 'kept-offered');
  await page.selectOption('#length-unit', 'frames');
  await page.fill('#length-value', '90');
  assert.match(await page.textContent('#device'), /^Starting the engine/, 'the engine has no device yet');
  await page.click('#use-kept');
  await page.waitForFunction(() => document.querySelector('#train-state')?.dataset.state === 'trained', null, { timeout: 60_000 });
  assert.match(await page.textContent('#train-state'), /loaded from the last model kept in this browser/);
  await generate(page, 5);
  const second = await download(page, 'kept-second.bvh');
  assert.ok(readFileSync(first.path).equals(readFileSync(second.path)), 'the kept model makes the same result');
  await screenshot(page, 'kept-loaded');
  assert.deepEqual(page.errors, []);
  await page.context().close();
});

test('without IndexedDB the page says models are not kept, and goes on', { skip }, async () => {
  const blocked = () => Object.defineProperty(window, 'indexedDB', { get() { throw new DOMException('blocked', 'SecurityError'); } });
  const page = await openClip(link, { init: blocked });
  await state(page, 'unavailable');
  assert.match(await page.textContent('#kept-model'), /^Not kept: this browser keeps no data for the page/);
  assert.deepEqual(page.errors, []);
  await page.context().close();
});

test('when the storage is full the page says so after training, and the result still comes', { skip }, async () => {
  const full = () => {
    IDBObjectStore.prototype.put = function put() { throw new DOMException('The quota has been exceeded.', 'QuotaExceededError'); };
  };
  const page = await openClip(link, { init: full });
  await train(page, 90);
  await state(page, 'unavailable');
  assert.match(await page.textContent('#kept-model'), /storage for the page is full/);
  await page.waitForSelector('#result-info');
  await screenshot(page, 'kept-full');
  assert.deepEqual(page.errors, []);
  await page.context().close();
});
