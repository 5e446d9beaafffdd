//! The worker side of the page: `worker.js` loads this same wasm module in a dedicated web
//! worker and hands every message to [`worker_handle`], so planning never freezes the page.
//! Requests and responses travel as structured-clone values made by `serde-wasm-bindgen`.

use crate::engine::{Engine, Request, Response};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

thread_local! {
    static ENGINE: RefCell<Engine> = RefCell::new(Engine::default());
}

fn post(response: &Response) {
    let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let value = serde_wasm_bindgen::to_value(response)
        .unwrap_or_else(|e| JsValue::from_str(&format!("the engine's answer did not encode: {e}")));
    // A failed post means the page has gone; nobody is left to tell.
    let _ = scope.post_message(&value);
}

/// Answers one request from the page, posting each response (progress first) as it is ready.
#[wasm_bindgen]
pub fn worker_handle(message: JsValue) {
    let request: Request = match serde_wasm_bindgen::from_value(message) {
        Ok(r) => r,
        Err(e) => {
            return post(&Response::Failed {
                error: format!("the page sent a request the engine cannot read: {e}"),
            })
        }
    };
    ENGINE.with(|engine| engine.borrow_mut().handle(request, &mut |r| post(&r)));
}
