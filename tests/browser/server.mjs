// Static file servers for the browser tests, on 127.0.0.1 only.
//
// `app` serves dist/ (the trunk build) at its root and again under /motif/ (as a static host serves
// a site from a sub-path), and, under /bvh/, the shared test clips, same-origin.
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

function handler(roots) {
  return async (request, response) => {
    const path = decodeURIComponent(new URL(request.url, 'http://x').pathname);
    for (const [prefix, dir] of roots) {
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

/** Starts both servers; returns their base URLs and a close function. */
export async function startServers({ dist, bvh }) {
  const app = createServer(handler([['/bvh/', bvh], [SUB_PATH, dist], ['/', dist]]));
  const foreign = createServer(handler([['/bvh/', bvh]]));
  const [appPort, foreignPort] = [await listen(app), await listen(foreign)];
  return {
    app: `http://127.0.0.1:${appPort}`,
    foreign: `http://127.0.0.1:${foreignPort}`,
    // Idle keep-alive connections are closed too: after close() nothing more is served.
    close: () => Promise.all([app, foreign].map((s) => new Promise((ok) => {
      s.close(ok);
      s.closeAllConnections();
    }))),
  };
}
