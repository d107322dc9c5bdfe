// The synthetic creatures from the demo menu: every leg's feet marked, the whole walk inside the
// canvas at first view, and a click on a joint adds or removes a contact joint.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { PLANTED, TRACK, colourPixels, launch, openPage, screenshot, servers } from './common.mjs';

let srv, browser;
before(async () => { srv = await servers(); browser = await launch({ webgpu: false }); });
after(async () => { await browser?.close(); await srv?.close(); });

async function seek(page, time) {
  await page.$eval('#scrub', (el, t) => { el.value = String(t); el.dispatchEvent(new Event('input', { bubbles: true })); }, time);
  await page.waitForTimeout(150);
}

const CREATURES = [['quadruped', 8, 4], ['hexapod', 12, 6]];

for (const [name, feet, legs] of CREATURES) {
  test(`the ${name} from the demo menu is framed whole with every leg's feet marked`, async () => {
    const page = await openPage(browser, srv.app + '/');
    await page.selectOption('#demo-clip', name);
    await page.waitForFunction((n) => document.querySelector('#source').textContent.includes(`${n}.bvh`), name);
    assert.equal(await page.getAttribute('#feet', 'data-count'), String(feet));
    assert.match(await page.textContent('#feet'), new RegExp(`\\(${legs} legs\\)`));
    await page.keyboard.press(' ');
    await page.waitForFunction(() => document.querySelector('#play').textContent === 'Play');
    const end = Number(await page.getAttribute('#scrub', 'max'));
    let planted = 0;
    const margins = [];
    // The first, last and eight moments between: the figure stays inside the canvas all along.
    for (let k = 0; k <= 9; k++) {
      await seek(page, (end * k) / 9.0001);
      const png = (await page.locator('#viewer').screenshot()).toString('base64');
      const figure = await colourPixels(page, png, TRACK);
      assert.ok(figure.count > 0, `${name} at ${k}/9: the figure is drawn`);
      const [x0, y0, x1, y1] = figure.box;
      const margin = Math.min(x0, y0, figure.width - 1 - x1, figure.height - 1 - y1);
      margins.push(margin);
      assert.ok(margin > 0, `${name} at ${k}/9: the figure ${figure.box} touches the edge of the ${figure.width} × ${figure.height} canvas`);
      planted += (await colourPixels(page, png, PLANTED)).count;
    }
    console.log(`${name}: smallest margin to the canvas edge ${Math.min(...margins)} px over 10 moments`);
    assert.ok(planted > 0, `${name}: planted feet are marked`);
    await screenshot(page, name);
    assert.deepEqual(page.errors, []);
  });
}

test('a click on a foot removes it as a contact joint, and the found ones come back', async () => {
  const page = await openPage(browser, srv.app + '/?clip=hexapod');
  await page.waitForFunction(() => document.querySelector('#source').textContent.includes('hexapod.bvh'));
  await page.keyboard.press(' ');
  await page.waitForFunction(() => document.querySelector('#play').textContent === 'Play');
  const png = (await page.locator('#viewer').screenshot()).toString('base64');
  const ring = await colourPixels(page, png, PLANTED);
  assert.ok(ring.count > 0, 'a planted foot is marked');
  // The ring's centre is a planted foot.
  await page.click('#viewer', { position: { x: ring.centre[0], y: ring.centre[1] } });
  await page.waitForFunction(() => document.querySelector('#feet').dataset.count === '11');
  assert.match(await page.textContent('#clip'), /Chosen by hand/);
  await screenshot(page, 'hexapod-foot-removed');
  await page.click('#found-feet');
  await page.waitForFunction(() => document.querySelector('#feet').dataset.count === '12');
  assert.deepEqual(page.errors, []);
});
