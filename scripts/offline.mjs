// Trunk's post-build hook (Trunk.toml): where the build has a service worker (www/sw.js, in the
// builds of index.html), writes into it the build's file names, each with its integrity (a SHA-256
// of its bytes), and an id hashed from them, so each build keeps its own cache, a changed file makes
// the browser update, and the worker keeps only bytes of its own build. The offline spec runs it
// too (TRUNK_STAGING_DIR=DIR), over copies of a build it changes into two deploys.
import { createHash } from 'node:crypto';
import { existsSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const PLACEHOLDER = "const BUILD = { id: '', files: {} };";

const dir = process.env.TRUNK_STAGING_DIR;
if (!dir) throw new Error('scripts/offline.mjs runs as trunk\'s post_build hook, which names TRUNK_STAGING_DIR');
const sw = join(dir, 'sw.js');
if (existsSync(sw)) {
  const names = readdirSync(dir, { withFileTypes: true }).filter((f) => f.isFile() && f.name !== 'sw.js').map((f) => f.name).sort();
  const files = Object.fromEntries(names.map((name) => [name, `sha256-${createHash('sha256').update(readFileSync(join(dir, name))).digest('base64')}`]));
  const id = createHash('sha256').update(JSON.stringify(files)).digest('hex').slice(0, 16);
  const source = readFileSync(sw, 'utf8');
  if (!source.includes(PLACEHOLDER)) throw new Error(`${sw} has no line \`${PLACEHOLDER}\` to fill in`);
  writeFileSync(sw, source.replace(PLACEHOLDER, `const BUILD = ${JSON.stringify({ id, files })};`));
  console.log(`sw.js keeps build ${id}: ${names.join(', ')}`);
}
