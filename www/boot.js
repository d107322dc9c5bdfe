// Loads the wasm app. Kept out of index.html so the Content-Security-Policy allows no inline script.
// It first checks what the app needs, so that a browser without it gets a sentence instead of a
// blank page; hence no top-level await or other newer syntax here.
const BROWSERS = 'Chrome or Edge 91 or later, Firefox 114 or later, or Safari 16.4 or later';
const boot = document.getElementById('motif-boot');

function refuse(problem, advice) {
  if (window.motifEngine) window.motifEngine.worker.terminate();
  const box = document.createElement('div');
  box.className = 'boot-error';
  box.setAttribute('role', 'alert');
  const title = document.createElement('h1');
  title.textContent = 'Motif could not start';
  const line = document.createElement('p');
  line.id = 'boot-error';
  line.textContent = `${problem}. ${advice}.`;
  box.append(title, line);
  document.body.append(box);
}

// The smallest module that uses a SIMD instruction (as in the wasm-feature-detect package).
const SIMD = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11]);

function moduleWorkers() {
  let asked = false;
  // A browser that knows module workers reads `type`; it does so before parsing the URL, which
  // here does not parse, so no worker starts.
  try {
    new Worker('http://[', { get type() { asked = true; return 'module'; } });
  } catch (e) { /* the URL */ }
  return asked;
}

function missing() {
  if (typeof WebAssembly !== 'object') return 'This browser runs no WebAssembly (or it is turned off in its settings)';
  if (!WebAssembly.validate(SIMD)) return 'This browser\'s WebAssembly has no SIMD instructions';
  if (typeof Worker !== 'function' || !moduleWorkers()) return 'This browser cannot start module workers';
  return null;
}

// The engine's worker starts before the page's bundle does, so that the engine downloads and
// compiles while the page compiles and starts. The page takes it from window.motifEngine
// (src/app/client.rs) with the events it fired until then, which these handlers keep for it.
function startEngine() {
  const worker = new Worker(new URL('worker.js', import.meta.url), { type: 'module' });
  const early = [];
  worker.onmessage = worker.onerror = function (event) { early.push(event); };
  window.motifEngine = { worker: worker, early: early };
  return worker;
}

// index.html names its service worker (www/sw.js); it is registered once the engine has loaded,
// so that keeping the build for offline use neither competes with the first load's downloads nor
// repeats them: every file is then in the HTTP cache, where the worker takes it from. The
// development page names none (scripts/dev-page.sh).
function keepOffline(engine) {
  const sw = document.querySelector('meta[name="motif-service-worker"]');
  // A page it serves already has it: the browser checks for a new build on each visit itself.
  if (!sw || !('serviceWorker' in navigator) || navigator.serviceWorker.controller) return;
  engine.addEventListener('message', function () {
    navigator.serviceWorker.register(new URL(sw.content, document.baseURI)).catch(function (e) {
      console.warn(`Motif will not open offline: its service worker did not register (${e.message || e})`);
    });
  }, { once: true });
}

async function start() {
  const problem = missing();
  if (problem) return refuse(problem, `Motif needs WebAssembly with SIMD and module workers: ${BROWSERS} will work`);
  const reload = 'Check the connection and reload the page';
  let init;
  try {
    ({ default: init } = await import(boot.dataset.js));
  } catch (e) {
    return refuse(`The app's script ${boot.dataset.js} did not load (${e.message || e})`, reload);
  }
  let wasm;
  try {
    const response = await fetch(boot.dataset.wasm);
    if (!response.ok) return refuse(`The app's WebAssembly ${boot.dataset.wasm} could not be fetched (HTTP ${response.status})`, reload);
    wasm = await response.arrayBuffer();
  } catch (e) {
    return refuse(`The app's WebAssembly ${boot.dataset.wasm} could not be fetched (${e.message || e})`, reload);
  }
  // The page's bytes come first, with the whole bandwidth (on a slow link, downloading both at
  // once made the page interactive later); the engine's download then runs while the page
  // compiles and starts.
  keepOffline(startEngine());
  try {
    await init({ module_or_path: wasm });
  } catch (e) {
    refuse(`The app's WebAssembly did not start (${e.message || e})`, `Reload the page; if it fails again, try ${BROWSERS}`);
  }
}

start();
