// The page's workers: each loads the app's wasm module (built with wasm-bindgen --target
// no-modules) and hands it every message. `worker.js` plans the robots' steps;
// `worker.js?playground` is the PDDL playground's, one search at a time (the page ends it to
// stop a search). Messages that arrive while the module loads wait in a queue.
importScripts('pkg/courtesy_web.js');
const handler = self.location.search === '?playground' ? 'playground_handle' : 'worker_handle';
const waiting = [];
self.onmessage = (e) => waiting.push(e.data);
wasm_bindgen('pkg/courtesy_web_bg.wasm').then(() => {
  self.onmessage = (e) => wasm_bindgen[handler](e.data);
  for (const m of waiting.splice(0)) wasm_bindgen[handler](m);
}, (err) => {
  // Every request, queued or later, is answered, so that the page is never left waiting.
  const failed = () => self.postMessage({ Failed: { error: 'the planner did not load in the worker: ' + err } });
  self.onmessage = failed;
  for (const m of waiting.splice(0)) failed();
});
