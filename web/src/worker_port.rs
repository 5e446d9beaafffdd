//! The page's end of a web worker: starts it, posts requests as structured-clone values made by
//! `serde-wasm-bindgen`, and tells a callback each answer, or in words why there was none. The
//! robots' engine ([`crate::app`]) and the PDDL playground ([`crate::playground::page`]) each
//! talk to their own worker through one.
//!
//! The first message a worker gets is the page's own compiled WebAssembly module: the worker
//! instantiates it rather than fetching and compiling the 11 MB module a second time (measured
//! in `docs/web.md`).

use serde::de::DeserializeOwned;
use serde::Serialize;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// A running worker and the page's handlers of what it says. Dropping it ends the worker.
pub struct WorkerPort {
    worker: web_sys::Worker,
    _on_message: Closure<dyn FnMut(web_sys::MessageEvent)>,
    _on_error: Closure<dyn FnMut(web_sys::ErrorEvent)>,
}

impl WorkerPort {
    /// Starts the worker script at `url`, which errors call `what` (e.g. "the planning
    /// worker"); `answer` is told each answer it posts, or why an answer could not be read or the
    /// worker failed.
    pub fn start<A: DeserializeOwned + 'static>(
        url: &str,
        what: &'static str,
        answer: impl Fn(Result<A, String>) + 'static,
    ) -> Result<WorkerPort, String> {
        let worker = web_sys::Worker::new(url).map_err(|e| format!("{what} did not start: {e:?}"))?;
        let answer = Rc::new(answer);
        let told = answer.clone();
        let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
            told(
                serde_wasm_bindgen::from_value::<A>(e.data())
                    .map_err(|err| format!("{what} sent what the page cannot read: {err}")),
            )
        });
        let on_error = Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(move |e: web_sys::ErrorEvent| {
            answer(Err(format!("{what} failed: {} ({}:{})", e.message(), e.filename(), e.lineno())))
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        // If the module cannot be given, `worker.js` fetches it itself on the first request.
        let module = wasm_bindgen::module();
        if module.is_instance_of::<js_sys::WebAssembly::Module>() {
            let _ = worker.post_message(&module);
        }
        Ok(WorkerPort { worker, _on_message: on_message, _on_error: on_error })
    }

    /// Posts `request`; an error says why it did not go.
    pub fn post<R: Serialize>(&self, request: &R) -> Result<(), String> {
        let value = serde_wasm_bindgen::to_value(request).map_err(|e| e.to_string())?;
        self.worker.post_message(&value).map_err(|e| format!("{e:?}"))
    }
}

impl Drop for WorkerPort {
    fn drop(&mut self) {
        // Unhooked first: a message already on its way must not call a dropped closure.
        self.worker.set_onmessage(None);
        self.worker.set_onerror(None);
        self.worker.terminate();
    }
}
