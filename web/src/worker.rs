//! The worker side of the page: `worker.js` loads this same wasm module in a dedicated web
//! worker and hands every message to [`worker_handle`], so planning never freezes the page.
//! Requests and responses travel as structured-clone values made by `serde-wasm-bindgen`.
//!
//! The learned models are not in the wasm module: a session with the learned estimator first
//! fetches its world's models (`models/<world>/<robot>.onnx`, beside the page), once; requests
//! that arrive meanwhile wait, so they are still answered in order.

use crate::engine::{Engine, FetchedModels, Request, Response};
use courtesy_core::anticipatory_cost::learned::model_path;
use courtesy_core::WorldKind;
use std::cell::RefCell;
use std::collections::{BTreeMap, VecDeque};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;

thread_local! {
    static ENGINE: RefCell<Engine> = RefCell::new(Engine::default());
    /// While models are being fetched: the messages that came in since, in order.
    static WAITING: RefCell<Option<VecDeque<JsValue>>> = const { RefCell::new(None) };
}

/// Posts `answer` to the page (the engine's or the playground's).
fn post<T: serde::Serialize>(answer: &T) {
    let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let value = serde_wasm_bindgen::to_value(answer)
        .unwrap_or_else(|e| JsValue::from_str(&format!("the worker's answer did not encode: {e}")));
    // A failed post means the page has gone; nobody is left to tell.
    let _ = scope.post_message(&value);
}

/// Answers one request from the page, posting each response (progress first) as it is ready.
#[wasm_bindgen]
pub fn worker_handle(message: JsValue) {
    let queued = WAITING.with(|w| match w.borrow_mut().as_mut() {
        Some(queue) => {
            queue.push_back(message.clone());
            true
        }
        None => false,
    });
    if queued {
        return;
    }
    let request: Request = match serde_wasm_bindgen::from_value(message.clone()) {
        Ok(r) => r,
        Err(e) => {
            return post(&Response::Failed {
                error: format!("the page sent a request the engine cannot read: {e}"),
            })
        }
    };
    if let Some((kind, robots)) = ENGINE.with(|e| e.borrow().models_needed(&request)) {
        WAITING.with(|w| *w.borrow_mut() = Some(VecDeque::from([message])));
        // The requests go out now, not when the future is first polled (after this returns),
        // so that the world is built and grounded while the models download.
        let fetches = start_fetches(kind, &robots);
        wasm_bindgen_futures::spawn_local(async move {
            let fetched = fetched_models(fetches).await;
            ENGINE.with(|e| e.borrow_mut().provide_models(kind, fetched));
            let waiting = WAITING.with(|w| w.borrow_mut().take()).unwrap_or_default();
            // A message may start another fetch; those after it then queue behind it again.
            for m in waiting {
                worker_handle(m);
            }
        });
        ENGINE.with(|e| e.borrow_mut().prepare(&request));
        return;
    }
    ENGINE.with(|engine| engine.borrow_mut().handle(request, &mut |r| post(&r)));
}

/// Answers one request of the PDDL playground's own worker (`worker.js?playground`), posting progress
/// as the search goes and then the answer.
#[wasm_bindgen]
pub fn playground_handle(message: JsValue) {
    use crate::playground::{handle, PlayRequest, PlayResponse};
    match serde_wasm_bindgen::from_value::<PlayRequest>(message) {
        Ok(request) => handle(request, std::rc::Rc::new(|r| post(&r))),
        Err(e) => post(&PlayResponse::Failed {
            error: format!("the page sent a request the playground cannot read: {e}"),
        }),
    }
}

/// One model's request under way: the robot, the model's path, the response to come.
type Fetch = (String, String, js_sys::Promise);

/// Requests each robot's model of a `kind` world from beside the page, side by side.
fn start_fetches(kind: WorldKind, robots: &[String]) -> Vec<Fetch> {
    let scope: web_sys::WorkerGlobalScope = js_sys::global().unchecked_into();
    robots
        .iter()
        .map(|r| {
            let path = model_path(kind, r);
            let promise = scope.fetch_with_str(&path);
            (r.clone(), path, promise)
        })
        .collect()
}

/// The models that `pending` requested, or why one could not be had.
async fn fetched_models(pending: Vec<Fetch>) -> FetchedModels {
    let said = |e: JsValue| e.as_string().or_else(|| js_sys::JSON::stringify(&e).ok().map(String::from));
    let mut out = BTreeMap::new();
    for (robot, path, promise) in pending {
        let failed = |why: String| format!("could not fetch {path}: {why}");
        let response: web_sys::Response = JsFuture::from(promise)
            .await
            .map_err(|e| failed(said(e).unwrap_or_else(|| "network error".into())))?
            .unchecked_into();
        if !response.ok() {
            return Err(failed(format!("HTTP {} {}", response.status(), response.status_text())));
        }
        let body = response.array_buffer().map_err(|e| failed(said(e).unwrap_or_default()))?;
        let bytes = JsFuture::from(body).await.map_err(|e| failed(said(e).unwrap_or_default()))?;
        out.insert(robot, js_sys::Uint8Array::new(&bytes).to_vec());
    }
    Ok(out)
}
