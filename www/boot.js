// Loads the wasm app. Kept out of index.html so the Content-Security-Policy allows no inline script.
const boot = document.getElementById('motif-boot');
const { default: init } = await import(boot.dataset.js);
await init({ module_or_path: boot.dataset.wasm });
