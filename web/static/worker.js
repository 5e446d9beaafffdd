// The page's workers: each runs the app's wasm module (built with wasm-bindgen --target
// no-modules) and hands it every message. `worker.js` plans the robots' steps;
// `worker.js?playground` is the PDDL playground's, one search at a time (the page ends it to
// stop a search). The page's first message is its own compiled module, which the worker
// instantiates without fetching or compiling it again; any other first message (a page that
// has none to give) makes it fetch the module. Messages that arrive while the module loads
// wait in a queue.
importScripts('pkg/courtesy_web.js');
const handler = self.location.search === '?playground' ? 'playground_handle' : 'worker_handle';
const waiting = [];
const PATH = 'pkg/courtesy_web_bg.wasm';
const load = (module_or_path) => wasm_bindgen({ module_or_path }).then(() => {
  self.onmessage = (e) => wasm_bindgen[handler](e.data);
  for (const m of waiting.splice(0)) wasm_bindgen[handler](m);
}, (err) => {
  // A module the page gave that would not run: fetch it once before giving up.
  if (module_or_path !== PATH) return load(PATH);
  // Every request, queued or later, is answered, so that the page is never left waiting.
  const failed = () => self.postMessage({ Failed: { error: 'the planner did not load in the worker: ' + err } });
  self.onmessage = failed;
  for (const m of waiting.splice(0)) failed();
});
self.onmessage = (e) => {
  self.onmessage = (e) => waiting.push(e.data);
  if (e.data instanceof WebAssembly.Module) {
    load(e.data);
  } else {
    waiting.push(e.data);
    load(PATH);
  }
};
