// Trunk's post-build hook (Trunk.toml): where the build has a service worker (www/sw.js, the
// optimised site's only), writes into it the build's file names and an id hashed from their
// contents, so each build keeps its own cache and a changed file makes the browser update.
import { createHash } from 'node:crypto';
import { existsSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const dir = process.env.TRUNK_STAGING_DIR;
if (!dir) throw new Error('scripts/offline.mjs runs as trunk\'s post_build hook, which names TRUNK_STAGING_DIR');
const sw = join(dir, 'sw.js');
if (existsSync(sw)) {
  const PLACEHOLDER = "const BUILD = { id: '', files: [] };";
  const files = readdirSync(dir, { withFileTypes: true }).filter((f) => f.isFile() && f.name !== 'sw.js').map((f) => f.name).sort();
  const hash = createHash('sha256');
  for (const name of files) hash.update(`${name}\0`).update(readFileSync(join(dir, name)));
  const build = { id: hash.digest('hex').slice(0, 16), files };
  const source = readFileSync(sw, 'utf8');
  if (!source.includes(PLACEHOLDER)) throw new Error(`${sw} has no line \`${PLACEHOLDER}\` to fill in`);
  writeFileSync(sw, source.replace(PLACEHOLDER, `const BUILD = ${JSON.stringify(build)};`));
  console.log(`sw.js keeps build ${build.id}: ${files.join(', ')}`);
}
