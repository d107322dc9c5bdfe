// Static file servers for the browser tests, on 127.0.0.1 only.
//
// `app` serves a trunk build (dist/ unless told) at its root and again under /motif/ (as a static
// host serves a site from a sub-path), and, under /bvh/, the shared test clips, same-origin. It
// counts the requests for each path, and can switch to another build (a deploy) while it runs.
// `foreign` serves the same clips from another port without CORS headers, so a ?clip= link to it
// fails the way a real cross-origin host without CORS does.
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize, resolve } from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript',
  '.wasm': 'application/wasm',
  '.css': 'text/css',
  '.bvh': 'text/plain; charset=utf-8',
};

// `roots`: [path prefix, () => the directory it serves now], first match first.
function handler(roots, requests = new Map()) {
  return async (request, response) => {
    const path = decodeURIComponent(new URL(request.url, 'http://x').pathname);
    requests.set(path, (requests.get(path) ?? 0) + 1);
    for (const [prefix, root] of roots) {
      const dir = root();
      if (!path.startsWith(prefix)) continue;
      let rel = normalize(path.slice(prefix.length)).replace(/^(\.\.(\/|$))+/, '');
      if (rel === '' || rel === '.' || rel.endsWith('/')) rel = join(rel, 'index.html');
      const file = resolve(dir, rel);
      if (!file.startsWith(resolve(dir))) break;
      try {
        const body = await readFile(file);
        response.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream' });
        response.end(body);
      } catch {
        response.writeHead(404, { 'content-type': 'text/plain' });
        response.end('not found');
      }
      return;
    }
    response.writeHead(404, { 'content-type': 'text/plain' });
    response.end('not found');
  };
}

/** Where `app` serves dist/ a second time. */
export const SUB_PATH = '/motif/';

function listen(server) {
  return new Promise((ok) => server.listen(0, '127.0.0.1', () => ok(server.address().port)));
}

/** Starts both servers; returns their base URLs, `requests` (how many the app server had for each
 * path), `deploy(dir)`, which makes it serve the build in `dir` from then on, and a close function. */
export async function startServers({ dist, bvh }) {
  let site = dist;
  const requests = new Map();
  const app = createServer(handler([['/bvh/', () => bvh], [SUB_PATH, () => site], ['/', () => site]], requests));
  const foreign = createServer(handler([['/bvh/', () => bvh]]));
  const [appPort, foreignPort] = [await listen(app), await listen(foreign)];
  return {
    app: `http://127.0.0.1:${appPort}`,
    foreign: `http://127.0.0.1:${foreignPort}`,
    requests,
    deploy: (dir) => { site = dir; },
    // Idle keep-alive connections are closed too: after close() nothing more is served.
    close: () => Promise.all([app, foreign].map((s) => new Promise((ok) => {
      s.close(ok);
      s.closeAllConnections();
    }))),
  };
}
