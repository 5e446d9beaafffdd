// The planning worker: loads the app's wasm module (built with wasm-bindgen --target no-modules)
// and hands it each request. Requests that arrive while the module loads wait in a queue.
importScripts('pkg/courtesy_web.js');
const waiting = [];
self.onmessage = (e) => waiting.push(e.data);
wasm_bindgen('pkg/courtesy_web_bg.wasm').then(() => {
  self.onmessage = (e) => wasm_bindgen.worker_handle(e.data);
  for (const m of waiting.splice(0)) wasm_bindgen.worker_handle(m);
}, (err) => {
  self.postMessage({ Failed: { error: 'the planner did not load in the worker: ' + err } });
});
