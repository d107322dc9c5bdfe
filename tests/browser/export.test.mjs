// three.js as the real client of what the `motif` CLI exports, for every shared clip: GLTFLoader
// loads the .glb and BVHLoader the BVH Motif writes, and both put every joint and End Site where
// Motif's own FK (its CSV export) does, within 1e-3 of the skeleton's height.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, readFileSync, readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { ARTIFACTS, SHARED_BVH, launch, motifExport, threeErrors } from './common.mjs';

const clips = existsSync(SHARED_BVH) ? readdirSync(SHARED_BVH).filter((f) => f.endsWith('.bvh')).sort() : [];

test('three.js loads the .glb and BVH that motif export writes, joints where Motif puts them', { skip: clips.length === 0 && `${SHARED_BVH} absent: skipped` }, async () => {
  const dir = join(ARTIFACTS, 'export');
  mkdirSync(dir, { recursive: true });
  const browser = await launch({ webgpu: false });
  try {
    for (const clip of clips) {
      const input = join(SHARED_BVH, clip);
      const out = (ext) => join(dir, clip.replace(/\.bvh$/, `.${ext}`));
      const files = { glb: out('glb'), bvh: out('bvh'), csv: out('csv') };
      const conversion = motifExport(input, files.glb);
      motifExport(input, files.bvh);
      motifExport(input, files.csv);
      const e = await threeErrors(browser, files, conversion);
      // Every End Site is a node of its own, placed where Motif's FK puts it (the CSV's last columns).
      const text = readFileSync(input, 'utf8');
      const count = (pattern) => (text.match(pattern) ?? []).length;
      assert.equal(e.joints, count(/\b(ROOT|JOINT)\s/g) + count(/End Site/g), `${clip}: a glTF node per joint and End Site`);
      console.log(`${clip}: ${e.joints} joints and End Sites at frames ${e.frames.join(',')}; .glb ${statSync(files.glb).size} bytes; ` +
        `max error vs Motif FK: GLTFLoader ${e.glb.toExponential(2)}, BVHLoader ${e.bvh.toExponential(2)} × height`);
      assert.ok(e.glb <= 1e-3, `${clip}: GLTFLoader's joints are ${e.glb} heights off`);
      // three.js adds position channels to the OFFSET, Motif and Blender take them as the position:
      // a root's OFFSET is written as 0 so both agree, other joints' cannot be (MakeHuman's legs).
      if (/JOINT[^{]*\{\s*OFFSET[^\n]*\n\s*CHANNELS[^\n]*position/i.test(readFileSync(files.bvh, 'utf8'))) {
        console.log(`${clip}: BVHLoader not compared: joints below the root have position channels`);
      } else {
        assert.ok(e.bvh <= 1e-3, `${clip}: BVHLoader's joints are ${e.bvh} heights off`);
      }
    }
  } finally {
    await browser.close();
  }
});
