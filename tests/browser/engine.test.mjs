// The page and its engine worker: an answer the page no longer waits for is dropped, a crashed
// worker (an uncaught error, or a Rust panic) is restarted with the clip and the model kept, a model file for another skeleton and a
// message the worker cannot read are sentences on the page; and boot.js says what a browser lacks.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import {
  CLIP, ROOT, TRAIN_TIMEOUT, haveShared, launch, openPage, screenshot, servers, dropFile, readShared, train, generate,
} from './common.mjs';

const DEMO = readFileSync(join(ROOT, 'www/demo.bvh'), 'utf8');
const PROTOCOL_VERSION = Number(readFileSync(join(ROOT, 'crates/protocol/src/lib.rs'), 'utf8').match(/pub const VERSION: u32 = (\d+);/)[1]);
const skip = !haveShared && `../shared/bvh/${CLIP} absent: skipped`;

let srv, browser;
before(async () => { srv = await servers(); browser = await launch({ webgpu: false }); });
after(async () => { await browser?.close(); await srv?.close(); });

async function load(page, name, text) {
  await dropFile(page, name, text);
  await page.waitForFunction((name) => document.querySelector('#source').textContent.includes(name), name);
}

const state = (page) => page.$eval('#train-state', (e) => e.dataset.state);

test('a training cancelled by a new clip does not come back as a model for the new clip', { skip }, async () => {
  const page = await openPage(browser, srv.app + '/');
  await load(page, CLIP, readShared(CLIP));
  await page.selectOption('#preset', 'tiny');
  await page.waitForFunction(() => !document.querySelector('#train').disabled);
  await page.click('#train');
  await page.waitForFunction(() => document.querySelector('#progress')?.value > 0, null, { timeout: TRAIN_TIMEOUT });
  await load(page, 'other-skeleton.bvh', DEMO);
  // The cancelled training answers within a slice (50 ms) and a model write: give it plenty.
  for (let i = 0; i < 20; i++) {
    await page.waitForTimeout(250);
    assert.equal(await state(page), 'idle', 'the old clip\'s model was dropped');
    assert.equal(await page.$('#result-info'), null, 'nothing was generated for the new clip');
  }
  assert.deepEqual(page.errors, []);
});

test('a crashed engine restarts with the clip and model kept; wrong models and messages are sentences', { skip }, async () => {
  const page = await openPage(browser, srv.app + '/');
  await load(page, CLIP, readShared(CLIP));
  await train(page, 110);
  await page.waitForSelector('#result-info');
  const [file] = await Promise.all([page.waitForEvent('download'), page.click('#save-model')]);
  const model = join(ROOT, 'test-artifacts', 'engine-test.motif-model');
  await file.saveAs(model);

  // An uncaught error stops the worker the way a wasm trap (out of memory) does.
  const restarted = page.waitForEvent('worker');
  await page.workers()[0].evaluate(() => setTimeout(() => { throw new Error('test crash'); }));
  await page.waitForSelector('#error');
  assert.match(await page.textContent('#error'),
    /^The engine stopped \(.*test crash\) and was restarted: the clip and the trained model are kept\./);
  const worker = await restarted;
  await page.waitForFunction(() => !document.querySelector('#device').textContent.startsWith('Starting'), null, { timeout: 60_000 });
  assert.match(await page.textContent('#source'), new RegExp(CLIP));
  assert.equal(await state(page), 'trained');
  await generate(page, 9); // from the model the page gave back to the new worker
  await screenshot(page, 'engine-restarted');

  // A Rust panic (the test-only `crash` request): the panic hook's message reaches the page, and
  // the engine is restarted again with the same model bytes.
  const restartedAgain = page.waitForEvent('worker');
  const crash = { version: PROTOCOL_VERSION, id: 1_000_000, request: { kind: 'crash' } };
  await worker.evaluate((data) => self.dispatchEvent(new MessageEvent('message', { data })), crash);
  await page.waitForFunction(() => document.querySelector('#error')?.textContent.includes('asked to crash'));
  assert.match(await page.textContent('#error'), new RegExp('^The engine stopped \\(panicked at [\\s\\S]*the engine was asked to crash '
    + '\\(request 1000000\\)\\) and was restarted: the clip and the trained model are kept\\.'));
  const third = await restartedAgain;
  await page.waitForFunction(() => !document.querySelector('#device').textContent.startsWith('Starting'), null, { timeout: 60_000 });
  assert.match(await page.textContent('#source'), new RegExp(CLIP));
  assert.equal(await state(page), 'trained');
  await generate(page, 10);
  const [again] = await Promise.all([page.waitForEvent('download'), page.click('#save-model')]);
  const kept = join(ROOT, 'test-artifacts', 'engine-test-kept.motif-model');
  await again.saveAs(kept);
  assert.ok(readFileSync(kept).equals(readFileSync(model)), 'the model bytes survived two restarts');

  // A message the worker cannot read is answered, and the page says so.
  await third.evaluate(() => self.dispatchEvent(new MessageEvent('message', { data: { kind: 'train' } })));
  await page.waitForFunction(() => document.querySelector('#error')?.textContent.includes('without a version and id'));

  await load(page, 'other-skeleton.bvh', DEMO);
  await page.setInputFiles('#load-model', model);
  await page.waitForFunction(() => document.querySelector('#error')?.textContent.includes('another skeleton'));
  assert.match(await page.textContent('#error'), /^engine-test\.motif-model: the model was trained on another skeleton$/);
  assert.equal(await state(page), 'idle');
  await screenshot(page, 'engine-wrong-skeleton');
});

test('a Compare the engine cannot make is answered with a sentence, and the engine goes on', async () => {
  const page = await openPage(browser, srv.app + '/');
  await page.waitForFunction(() => !document.querySelector('#train').disabled); // the worker found its device
  const [worker] = page.workers();
  // Requests a page never sends (it bounds the length and names only a model the engine holds): the
  // answers go to ids the page does not wait for, so they are read where the worker posts them.
  const requests = [
    { kind: 'compare', bvh: DEMO, frames: 0, seed: '1', gan: null },
    { kind: 'compare', bvh: DEMO, frames: 100_000_000, seed: '1', gan: null },
    { kind: 'compare', bvh: DEMO, frames: 900, seed: '1', gan: { model: 999, structure: 0 } },
  ];
  const answers = await worker.evaluate(async ([version, requests]) => {
    const posted = [];
    const post = self.postMessage.bind(self);
    self.postMessage = (message) => { posted.push(message); post(message); };
    requests.forEach((request, n) => self.dispatchEvent(new MessageEvent('message', { data: { version, id: 2_000_000 + n, request } })));
    while (posted.filter((m) => m.id >= 2_000_000).length < requests.length) await new Promise((r) => setTimeout(r, 50));
    return posted.filter((m) => m.id >= 2_000_000).sort((a, b) => a.id - b.id).map((m) => m.reply);
  }, [PROTOCOL_VERSION, requests]);
  assert.deepEqual(answers, [
    { kind: 'failed', message: "0 frames is outside 0.25×–8× of the input's 900 (225–7200 frames)" },
    { kind: 'failed', message: "100000000 frames is outside 0.25×–8× of the input's 900 (225–7200 frames)" },
    { kind: 'failed', message: "the GAN's row: the engine no longer holds that model: train or load it again" },
  ]);
  await page.waitForTimeout(500);
  assert.equal(await page.$('#error'), null, 'the engine did not stop');
  assert.deepEqual(page.errors, []);
});

/** The page as a browser lacking something sees it: `prepare` takes that away first. */
async function bootError(prepare) {
  const context = await browser.newContext();
  try {
    const page = await context.newPage();
    await prepare(page);
    await page.goto(srv.app + '/');
    await page.waitForSelector('#boot-error', { timeout: 30_000 });
    return await page.textContent('#boot-error');
  } finally {
    await context.close();
  }
}

test('boot.js says what the browser lacks, and which browsers work', async () => {
  const browsers = /Chrome or Edge 91 or later, Firefox 114 or later, or Safari 16\.4 or later will work\.$/;
  const simd = await bootError((page) => page.addInitScript(() => { WebAssembly.validate = () => false; }));
  assert.match(simd, /^This browser's WebAssembly has no SIMD instructions\. /);
  assert.match(simd, browsers);
  const workers = await bootError((page) => page.addInitScript(() => { window.Worker = function Worker() {}; }));
  assert.match(workers, /^This browser cannot start module workers\. /);
  const wasm = await bootError((page) => page.addInitScript(() => { delete window.WebAssembly; }));
  assert.match(wasm, /^This browser runs no WebAssembly/);
  const fetched = await bootError((page) => page.route('**/*.wasm', (route) => route.fulfill({ status: 404, body: '' })));
  assert.match(fetched, /^The app's WebAssembly \S+\.wasm could not be fetched \(HTTP 404\)\. Check the connection/);
});
