// The optimised site's service worker (boot.js registers it; the development page has none): it
// keeps every file of one build in a cache named for that build and serves them from there, so the
// app opens offline after its first load. A new build has another BUILD, so the browser installs
// its worker on the next visit; that one fetches the new files, takes over and drops the old cache.
// Paths are relative to this script, so the site works from any sub-path of its host.

// scripts/offline.mjs writes the build's id (a hash of its files) and file names here when trunk
// builds the site.
const BUILD = { id: '', files: [] };

const CACHE = `motif-${BUILD.id}`;

self.addEventListener('install', (event) => {
  if (!BUILD.id) throw new Error('sw.js was copied without scripts/offline.mjs: it names no build to keep');
  event.waitUntil(caches.open(CACHE).then((cache) => cache.addAll(['./', ...BUILD.files])).then(() => self.skipWaiting()));
});

self.addEventListener('activate', (event) => {
  const old = (name) => name.startsWith('motif-') && name !== CACHE;
  event.waitUntil(caches.keys().then((names) => Promise.all(names.filter(old).map((name) => caches.delete(name)))));
});

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (request.method !== 'GET' || !request.url.startsWith(self.registration.scope)) return;
  // A page link's query (?clip=…) is the app's business: every navigation gets the one index.html.
  const found = caches.open(CACHE).then((cache) => cache.match(request, { ignoreSearch: request.mode === 'navigate' }));
  event.respondWith(found.then((response) => response || fetch(request)));
});
