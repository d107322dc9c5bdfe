// The engine worker: loads the same wasm as the page; in a worker, the app starts its engine
// (device, training, generation) instead of the UI. The page passes the file names in the URL.
const params = new URL(self.location.href).searchParams;
const { default: init } = await import(params.get('js'));
await init({ module_or_path: params.get('wasm') });
