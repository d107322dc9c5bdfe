// The player's controls on the synthetic demo clips: speed, frame step, scrubbing, a loop range
// dragged on the timeline, camera follow, the joint name on hover, trimming the input before
// training, and the stale-model flag. The clock is read from the readout's data attributes,
// which the viewer writes on every new frame.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { PLANTED, TRACK, colourPixels, drag, launch, openPage, screenshot, selection, servers, train } from './common.mjs';

let srv, browser;
before(async () => { srv = await servers(); browser = await launch({ webgpu: false }); });
after(async () => { await browser?.close(); await srv?.close(); });

async function open(clip, options) {
  const page = await openPage(browser, `${srv.app}/?clip=${clip}`, options);
  await page.waitForFunction((n) => document.querySelector('#source').textContent.includes(`${n}.bvh`), clip);
  await page.waitForFunction(() => document.querySelector('#readout').dataset.frame !== undefined);
  return page;
}

/** Waits until the `#speed` menu shows `speed`. */
const speedShown = (page, speed) => page.waitForFunction((s) => document.querySelector('#speed').value === s, speed);

const clock = (page) => page.$eval('#readout', (r) => ({
  frame: Number(r.dataset.frame), time: Number(r.dataset.time), playing: r.dataset.playing === 'true',
}));

async function pause(page) {
  if ((await page.textContent('#play')) === 'Pause') await page.keyboard.press(' ');
  await page.waitForFunction(() => document.querySelector('#readout').dataset.playing === 'false');
}

async function play(page) {
  if ((await page.textContent('#play')) === 'Play') await page.keyboard.press(' ');
  await page.waitForFunction(() => document.querySelector('#readout').dataset.playing === 'true');
}

/** Every frame the viewer shows over `ms` of wall time, with the player's clock at each:
 * `{ frames, rate }`, rate being clip seconds per wall second (wrap-arounds left out). */
function watch(page, ms) {
  return page.evaluate((ms) => new Promise((resolve) => {
    const readout = document.querySelector('#readout');
    const seen = [];
    const observer = new MutationObserver(() => seen.push({
      wall: performance.now() / 1000, frame: Number(readout.dataset.frame), time: Number(readout.dataset.time),
    }));
    observer.observe(readout, { attributes: true, attributeFilter: ['data-time'] });
    setTimeout(() => {
      observer.disconnect();
      let clip = 0;
      for (let i = 1; i < seen.length; i++) clip += Math.max(0, seen[i].time - seen[i - 1].time);
      const wall = seen.length > 1 ? seen[seen.length - 1].wall - seen[0].wall : 0;
      resolve({ frames: seen.map((s) => s.frame), rate: wall > 0 ? clip / wall : 0 });
    }, ms);
  }), ms);
}

test('speed changes how fast the frames advance, from the menu and the shortcuts', async () => {
  const page = await open('demo');
  await play(page);
  await page.selectOption('#speed', '0.5');
  const slow = await watch(page, 1500);
  for (let i = 0; i < 3; i++) await page.keyboard.press('='); // 0.5 → 1 → 1.5 → 2
  await speedShown(page, '2');
  const fast = await watch(page, 1500);
  console.log(`clip seconds per wall second: ${slow.rate.toFixed(2)} at 0.5×, ${fast.rate.toFixed(2)} at 2×`);
  assert.ok(slow.rate > 0, 'it plays at 0.5×');
  const ratio = fast.rate / slow.rate;
  assert.ok(ratio > 2.5 && ratio < 6, `2× plays ${ratio.toFixed(2)} times as fast as 0.5×, not about 4`);
  for (let i = 0; i < 10; i++) await page.keyboard.press('-');
  await speedShown(page, '0.1'); // the slowest
  for (let i = 0; i < 10; i++) await page.keyboard.press('+');
  await speedShown(page, '4'); // the fastest
  assert.deepEqual(page.errors, []);
});

test('a frame step moves exactly one frame and pauses', async () => {
  const page = await open('demo');
  await pause(page);
  // A first step puts the clock mid-frame: where the pause left it can be a hair from the next
  // frame (one run in six stepped from the frame shown to the one after its neighbour).
  const paused = (await clock(page)).frame;
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction((f) => Number(document.querySelector('#readout').dataset.frame) !== f, paused);
  const { frame } = await clock(page);
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction((f) => Number(document.querySelector('#readout').dataset.frame) !== f, frame);
  assert.equal((await clock(page)).frame, frame + 1);
  await page.click('button[aria-label="Next frame"]');
  await page.waitForFunction((f) => Number(document.querySelector('#readout').dataset.frame) === f + 2, frame);
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('ArrowLeft');
  await page.waitForFunction((f) => Number(document.querySelector('#readout').dataset.frame) === f, frame);
  // Still there a moment later: stepping paused playback.
  await watch(page, 300);
  const later = await clock(page);
  assert.deepEqual([later.frame, later.playing], [frame, false]);
  assert.deepEqual(page.errors, []);
});

test('scrubbing pauses while the bar is held and resumes when it is let go', async () => {
  const page = await open('demo');
  await play(page);
  const box = await page.locator('#scrub').boundingBox();
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + box.width * 0.2, y);
  await page.mouse.down();
  await page.waitForFunction(() => document.querySelector('#readout').dataset.playing === 'false');
  await page.mouse.move(box.x + box.width * 0.6, y, { steps: 6 });
  const held = await clock(page);
  assert.equal(held.playing, false, 'paused while held');
  assert.ok(held.frame > 0.45 * 900 && held.frame < 0.75 * 900, `the scrub bar moved the clip to frame ${held.frame}`);
  await screenshot(page, 'player-scrubbing');
  await page.mouse.up();
  await page.waitForFunction(() => document.querySelector('#readout').dataset.playing === 'true');
  // A paused clip stays paused after a scrub.
  await pause(page);
  await drag(page, '#scrub', 0.3, 0.4);
  await watch(page, 300);
  assert.equal((await clock(page)).playing, false, 'a scrub does not start a paused clip');
  assert.deepEqual(page.errors, []);
});

test('a range dragged on the timeline keeps playback inside it, and clears', async () => {
  const page = await open('demo');
  await page.selectOption('#speed', '4');
  await play(page);
  await drag(page, '#timeline', 0.3, 0.34);
  const range = await selection(page);
  assert.ok(range, 'the drag selected frames');
  console.log(`selected frames ${range.start}..${range.end} of ${range.frames}`);
  assert.ok(Math.abs(range.start - 0.3 * range.frames) <= 3 && Math.abs(range.end - 0.34 * range.frames) <= 3, JSON.stringify(range));
  await page.waitForFunction(([s, e]) => {
    const f = Number(document.querySelector('#readout').dataset.frame);
    return f >= s && f < e;
  }, [range.start, range.end]);
  const { frames } = await watch(page, 2000);
  assert.ok(frames.length > 10, `the clip plays (${frames.length} frames seen)`);
  const outside = frames.filter((f) => f < range.start || f >= range.end);
  assert.deepEqual(outside, [], 'no frame outside the range is shown');
  assert.ok(frames.some((f, i) => i > 0 && f < frames[i - 1]), 'playback went round the range');
  await screenshot(page, 'player-loop-range');
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => document.querySelector('#timeline').dataset.start === undefined);
  await page.waitForFunction(([s, e]) => {
    const f = Number(document.querySelector('#readout').dataset.frame);
    return f < s || f >= e;
  }, [range.start, range.end]);
  // [ and ] set the range's ends at the frame shown.
  await pause(page);
  const { frame } = await clock(page);
  await page.keyboard.press('[');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press(']');
  await page.waitForFunction((f) => document.querySelector('#timeline').dataset.end === String(f + 3), frame);
  assert.equal((await selection(page)).start, frame);
  assert.deepEqual(page.errors, []);
});

/** Where the first track is drawn at `k` of `moments` moments through the clip (paused). */
async function figureAt(page, k, moments) {
  const end = Number(await page.getAttribute('#scrub', 'max'));
  await page.$eval('#scrub', (el, t) => { el.value = String(t); el.dispatchEvent(new Event('input', { bubbles: true })); }, (end * k) / (moments - 1 + 1e-4));
  await page.waitForFunction((t) => Math.abs(Number(document.querySelector('#readout').dataset.time) - t) < 0.05, (end * k) / (moments - 1 + 1e-4));
  const png = (await page.locator('#viewer').screenshot()).toString('base64');
  const figure = await colourPixels(page, png, TRACK);
  const planted = (await colourPixels(page, png, PLANTED)).count;
  const [x0, y0, x1, y1] = figure.box;
  return {
    centre: [(x0 + x1) / 2, (y0 + y1) / 2],
    margin: Math.min(x0, y0, figure.width - 1 - x1, figure.height - 1 - y1),
    size: [figure.width, figure.height],
    planted,
  };
}

function spread(points) {
  const xs = points.map((p) => p.centre[0]);
  const ys = points.map((p) => p.centre[1]);
  return Math.hypot(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys));
}

for (const name of ['quadruped', 'hexapod']) {
  test(`camera follow keeps the ${name} centred and whole over its walk, feet marked`, async () => {
    const page = await open(name);
    await pause(page);
    const moments = 6;
    const still = [];
    for (let k = 0; k < moments; k++) still.push(await figureAt(page, k, moments));
    await page.keyboard.press('t');
    await page.waitForFunction(() => document.querySelector('#follow').checked);
    const followed = [];
    for (let k = 0; k < moments; k++) followed.push(await figureAt(page, k, moments));
    await screenshot(page, `${name}-follow`);
    const [width, height] = followed[0].size;
    const off = Math.max(...followed.map((f) => Math.hypot(f.centre[0] - width / 2, f.centre[1] - height / 2)));
    console.log(`${name}: the figure's centre moves ${spread(still).toFixed(0)} px without follow, ` +
      `${spread(followed).toFixed(0)} px with it (at most ${off.toFixed(0)} px from the canvas centre); ` +
      `smallest margin followed ${Math.min(...followed.map((f) => f.margin))} px`);
    assert.ok(spread(still) > 0.2 * width, `the ${name} travels across the still camera's view`);
    assert.ok(spread(followed) < 0.1 * width, `followed, the ${name} still moves ${spread(followed)} px`);
    assert.ok(off < 0.15 * width, `followed, the ${name} is ${off} px from the centre`);
    for (const [k, f] of followed.entries()) assert.ok(f.margin > 0, `${name} at ${k}: the figure touches the canvas edge`);
    assert.ok(followed.reduce((s, f) => s + f.planted, 0) > 0, 'planted feet are marked');
    assert.deepEqual(page.errors, []);
  });
}

test('hovering a joint shows its name', async () => {
  const page = await open('hexapod');
  await pause(page);
  const png = (await page.locator('#viewer').screenshot()).toString('base64');
  const ring = await colourPixels(page, png, PLANTED);
  assert.ok(ring.count > 0, 'a planted foot is marked');
  const box = await page.locator('#viewer').boundingBox();
  await page.mouse.move(box.x + ring.centre[0], box.y + ring.centre[1]);
  await page.waitForSelector('#joint-name:not([hidden])');
  const name = await page.textContent('#joint-name');
  const feet = await page.textContent('#feet');
  assert.ok(name.length > 0 && feet.includes(name), `hovered "${name}", a foot of ${feet}`);
  await screenshot(page, 'player-hover');
  await page.mouse.move(box.x + 3, box.y + 3);
  await page.waitForSelector('#joint-name[hidden]', { state: 'attached' });
  assert.deepEqual(page.errors, []);
});

// Records what the page asks the engine worker to train on (the request's clip and feet).
function recordTrainRequests() {
  window.__trainRequests = [];
  const post = Worker.prototype.postMessage;
  Worker.prototype.postMessage = function (message, ...rest) {
    const find = (v) => {
      if (!v || typeof v !== 'object') return null;
      if (typeof v.bvh === 'string' && typeof v.preset === 'string') return v;
      for (const value of v instanceof Map ? v.values() : Object.values(v)) {
        const found = find(value);
        if (found) return found;
      }
      return null;
    };
    const train = find(message);
    if (train) window.__trainRequests.push({ frames: Number(/Frames:\s*(\d+)/.exec(train.bvh)?.[1]), feet: train.feet ?? null });
    return post.call(this, message, ...rest);
  };
}

test('trim the input to the selection, train on it, and see when the model stands on other feet', async () => {
  const page = await open('hexapod', { init: recordTrainRequests });
  await pause(page);
  await drag(page, '#timeline', 0.1, 0.17);
  const range = await selection(page);
  const kept = range.end - range.start;
  await page.click('#trim');
  await page.waitForFunction((n) => document.querySelector('#clip').dataset.frames === String(n), kept);
  assert.match(await page.textContent('#trimmed'), new RegExp(`frames ${range.start + 1}–${range.end} \\(${kept} frames\\) of 900`));
  assert.equal(await selection(page), null, 'the trimmed clip has no selection yet');
  await page.selectOption('#length-unit', 'ratio');
  await page.fill('#length-value', '1');
  assert.match(await page.textContent('#length-result'), new RegExp(`^→ ${kept} frames`), 'the target length is the trimmed clip\'s');
  await screenshot(page, 'player-trimmed');

  // One foot clicked off, then trained: the request carries the trimmed clip and those feet.
  await pause(page);
  const found = Number(await page.getAttribute('#feet', 'data-count'));
  const png = (await page.locator('#viewer').screenshot()).toString('base64');
  const ring = await colourPixels(page, png, PLANTED);
  assert.ok(ring.count > 0, 'a planted foot is marked on the trimmed clip');
  await page.click('#viewer', { position: { x: ring.centre[0], y: ring.centre[1] } });
  await page.waitForFunction((n) => document.querySelector('#feet').dataset.count === String(n), found - 1);
  await train(page, kept);
  const first = await page.evaluate(() => window.__trainRequests.at(-1));
  assert.equal(first.frames, kept, 'training gets the trimmed clip');
  assert.equal(first.feet?.length, found - 1, 'training stands on the feet marked');
  assert.match(await page.textContent('#result-info'), new RegExp(`^${kept} frames`));
  assert.equal(await page.$('#stale-model'), null, 'the new model stands on the marked feet');

  // The found feet again: the model no longer matches them, until it is trained again.
  await page.click('#found-feet');
  await page.waitForSelector('#stale-model');
  assert.match(await page.textContent('#stale-model'), /other feet/);
  await screenshot(page, 'player-stale-model');
  await page.click('#train');
  await page.waitForFunction(() => document.querySelector('#train-state')?.dataset.state === 'running');
  await page.waitForFunction(() => document.querySelector('#train-state')?.dataset.state === 'trained', null, { timeout: 240_000 });
  const second = await page.evaluate(() => window.__trainRequests.at(-1));
  assert.equal(second.feet, null, 'trained again on the found feet');
  assert.equal(await page.$('#stale-model'), null, 'the flag clears once trained on the marked feet');

  // Back to the whole clip: a new input, nothing trained on it.
  await page.click('#untrim');
  await page.waitForFunction(() => document.querySelector('#clip').dataset.frames === '900');
  assert.equal(await page.getAttribute('#train-state', 'data-state'), 'idle');
  assert.equal(await page.$('#trimmed'), null);
  assert.deepEqual(page.errors, []);
});
