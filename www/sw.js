// The service worker of the builds of index.html (boot.js registers it; the development page has
// none): it keeps every file of one build in a cache named for that build and serves them from
// there, so the app opens offline after its first load. Paths are relative to this script, so the
// site works from any sub-path of its host.
//
// Updates: the browser checks this script on each visit. A new build's worker installs beside the
// running one and waits, so an open page keeps the files of its own build (a page of one build
// never talks to another build's engine); the next navigation, when it is the only page left,
// hands over to it (see `fetch`), and it drops the old build's cache.

// scripts/offline.mjs writes the build's id (a hash of its files) and each file's integrity here
// when trunk builds the site.
const BUILD = { id: '', files: {} };

const CACHE = `motif-${BUILD.id}`;
const PAGE = 'index.html';
const TAKE_OVER = 'take over';

// A file of this build, with exactly its bytes: the copy the page has just loaded where the HTTP
// cache still holds it (so a first visit downloads nothing twice), else the server's. A copy of
// another build (the unhashed names: index.html, worker.js, the engine's files) fails its
// integrity and is never kept.
async function fetchKept(name) {
  // The page was loaded as its directory (`./`), which is where the HTTP cache has it.
  const url = name === PAGE ? './' : name;
  const integrity = BUILD.files[name];
  try {
    return await fetch(new Request(url, { cache: 'force-cache', integrity }));
  } catch {
    return fetch(new Request(url, { cache: 'no-cache', integrity })).catch((e) => {
      throw new Error(`${name} of build ${BUILD.id} could not be kept (the server has another build, or none): ${e.message}`);
    });
  }
}

// All of the build or nothing: a cache that misses a file, or holds one of another build, would
// open the app half of one build and half of another.
async function keepBuild() {
  const names = Object.keys(BUILD.files);
  const responses = await Promise.all(names.map(fetchKept));
  const cache = await caches.open(CACHE);
  const page = responses[names.indexOf(PAGE)];
  try {
    await Promise.all([cache.put('./', page.clone()), ...names.map((name, i) => cache.put(name, responses[i]))]);
  } catch (e) {
    await caches.delete(CACHE);
    throw e;
  }
}

self.addEventListener('install', (event) => {
  if (!BUILD.id) throw new Error('sw.js was copied without scripts/offline.mjs: it names no build to keep');
  event.waitUntil(keepBuild());
});

self.addEventListener('activate', (event) => {
  const old = (name) => name.startsWith('motif-') && name !== CACHE;
  event.waitUntil(caches.keys().then((names) => Promise.all(names.filter(old).map((name) => caches.delete(name)))));
});

// The running worker asks the waiting one to take over (see `fetch`).
self.addEventListener('message', (event) => {
  if (event.data === TAKE_OVER) self.skipWaiting();
});

async function respond(request) {
  const navigate = request.mode === 'navigate';
  const { waiting } = self.registration;
  // A navigation that leaves no other page of this build open: the new build may take over, and
  // this navigation answers with a reload, which it serves (a page still open stays on its build).
  if (navigate && waiting && (await self.clients.matchAll()).length < 2) {
    waiting.postMessage(TAKE_OVER);
    // The icon as index.html's: a page without one makes the browser ask for /favicon.ico.
    return new Response('<!doctype html><link rel="icon" href="data:,">', { headers: { 'Content-Type': 'text/html', Refresh: '0' } });
  }
  // A page link's query (?clip=…) is the app's business: every navigation gets the one index.html.
  const cache = await caches.open(CACHE);
  return (await cache.match(request, { ignoreSearch: navigate })) || fetch(request);
}

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (request.method !== 'GET' || !request.url.startsWith(self.registration.scope)) return;
  event.respondWith(respond(request));
});
