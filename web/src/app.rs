//! The page as a Yew component: two tabs, the robots' page and the PDDL playground
//! ([`crate::playground::page`]). It owns the robots' [`Model`], draws it ([`crate::view`]), and
//! carries out the model's [`Effect`]s — requests to the planning engine (in a web worker, or
//! inline in tests), the URL fragment, downloads, the animation timer.

use crate::engine::{Engine, Request, Response};
use crate::model::{Effect, Model, Msg};
use crate::playground::link::{is_playground, PREFIX};
use crate::playground::page::Playground;
use crate::view;
use crate::worker_port::WorkerPort;
use gloo::timers::callback::{Interval, Timeout};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use yew::prelude::*;

/// Where the page's plans are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineKind {
    /// In a web worker loaded from `worker.js` (the page).
    Worker,
    /// On the page's own thread (tests, which have no `worker.js`).
    Inline,
}

/// The app's properties.
#[derive(Debug, Clone, PartialEq, Properties)]
pub struct AppProps {
    /// Where plans are made.
    pub engine: EngineKind,
    /// The scenario to start from (a URL fragment; empty: the default).
    #[prop_or_default]
    pub fragment: String,
}

enum Backend {
    Worker(WorkerPort),
    Inline(Rc<RefCell<Engine>>),
    /// The worker could not start; every request fails with this.
    Broken(String),
}

/// The page's tabs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tab {
    /// The robots: lessons, the map, the three policies.
    Robots,
    /// The PDDL playground.
    Playground,
}

/// What the page's component is told: the robots' model's messages, or a change of tab.
pub enum AppMsg {
    /// For the robots' model.
    Page(Msg),
    /// Show a tab.
    Tab(Tab),
}

impl From<Msg> for AppMsg {
    fn from(m: Msg) -> AppMsg {
        AppMsg::Page(m)
    }
}

/// Milliseconds between animation frames.
const FRAME_MS: u32 = 450;

/// The page.
pub struct App {
    model: Model,
    backend: Backend,
    timer: Option<Interval>,
    tab: Tab,
}

fn worker_backend(link: &yew::html::Scope<App>) -> Backend {
    let l = link.clone();
    let answer = move |r: Result<Response, String>| {
        l.send_message(Msg::Engine(r.unwrap_or_else(|error| Response::Failed { error })))
    };
    match WorkerPort::start("worker.js", "the planning worker", answer) {
        Ok(port) => Backend::Worker(port),
        Err(error) => Backend::Broken(error),
    }
}

impl App {
    fn send(&self, link: &yew::html::Scope<App>, request: Request) {
        match &self.backend {
            Backend::Worker(port) => {
                if let Err(error) = port.post(&request) {
                    link.send_message(Msg::Engine(Response::Failed {
                        error: format!("the request did not reach the worker: {error}"),
                    }));
                }
            }
            Backend::Inline(engine) => {
                // Later, not now: the page draws "planning…" first, as it does with a worker.
                let (engine, link) = (engine.clone(), link.clone());
                Timeout::new(0, move || {
                    engine.borrow_mut().handle(request, &mut |r| link.send_message(Msg::Engine(r)));
                })
                .forget();
            }
            Backend::Broken(error) => {
                link.send_message(Msg::Engine(Response::Failed { error: error.clone() }))
            }
        }
    }

    fn apply(&mut self, link: &yew::html::Scope<App>, effects: Vec<Effect>) {
        for effect in effects {
            match effect {
                Effect::Send(request) => self.send(link, request),
                // The address bar holds the shown tab's link.
                Effect::SetUrl(text) if self.tab == Tab::Robots => set_fragment(&text),
                Effect::SetUrl(_) => {}
                Effect::Download { name, text } => {
                    if let Err(e) = download(&name, &text) {
                        self.model.notice =
                            Some(crate::model::Notice::Error(format!("`{name}` was not offered: {e}")));
                    }
                }
                Effect::StartTimer => {
                    let link = link.clone();
                    self.timer = Some(Interval::new(FRAME_MS, move || link.send_message(Msg::Tick)));
                }
                Effect::StopTimer => self.timer = None,
            }
        }
    }
}

impl Component for App {
    type Message = AppMsg;
    type Properties = AppProps;

    fn create(ctx: &Context<Self>) -> Self {
        let backend = match ctx.props().engine {
            EngineKind::Worker => worker_backend(ctx.link()),
            EngineKind::Inline => Backend::Inline(Rc::new(RefCell::new(Engine::default()))),
        };
        let fragment = ctx.props().fragment.trim_start_matches('#');
        // A playground link opens the playground; the robots' page then opens on its default.
        let tab = if is_playground(fragment) { Tab::Playground } else { Tab::Robots };
        let (model, effects) = Model::from_fragment(if tab == Tab::Robots { fragment } else { "" });
        let mut app = App { model, backend, timer: None, tab };
        app.apply(ctx.link(), effects);
        app
    }

    fn update(&mut self, ctx: &Context<Self>, msg: Self::Message) -> bool {
        let msg = match msg {
            AppMsg::Page(m) => m,
            AppMsg::Tab(tab) => {
                if tab != self.tab {
                    self.tab = tab;
                    set_fragment(&match tab {
                        Tab::Robots => self.model.scenario.encode(),
                        Tab::Playground => PREFIX.to_string(),
                    });
                }
                return true;
            }
        };
        // For the end-to-end test: "interactive" once the worker has the world (the map is
        // drawn, the menus and tabs answer; the page stays busy, so stepping and editing wait,
        // while a link's steps are replayed), and "loaded" when those are planned too. The first
        // mark of each name is the page's.
        let mark = match &msg {
            Msg::Engine(Response::Started { .. }) => Some("courtesy-interactive"),
            Msg::Engine(Response::Loaded { .. }) => Some("courtesy-loaded"),
            _ => None,
        };
        let effects = self.model.update(msg);
        if let (Some(name), Some(p)) = (mark, web_sys::window().and_then(|w| w.performance())) {
            let _ = p.mark(name);
        }
        self.apply(ctx.link(), effects);
        true
    }

    fn rendered(&mut self, _ctx: &Context<Self>, first_render: bool) {
        // For the end-to-end test: the page is drawn and answers input (planning waits for the
        // worker, which may still be loading).
        if first_render {
            if let Some(p) = web_sys::window().and_then(|w| w.performance()) {
                let _ = p.mark("courtesy-rendered");
            }
        }
    }

    fn view(&self, ctx: &Context<Self>) -> Html {
        let link = ctx.link();
        let tab = |t: Tab, id: &'static str, panel: &'static str, name: &'static str| {
            html! {
                <button role="tab" id={id} aria-controls={panel} aria-selected={(self.tab == t).to_string()}
                    class={classes!("page-tab", (self.tab == t).then_some("active"))}
                    onclick={link.callback(move |_| AppMsg::Tab(t))}>{ name }</button>
            }
        };
        let engine = ctx.props().engine;
        let fragment = ctx.props().fragment.clone();
        html! {
            <>
                <nav class="page-tabs" role="tablist" aria-label="Courtesy">
                    { tab(Tab::Robots, "tab-robots", "robots-panel", "Robots and lessons") }
                    { tab(Tab::Playground, "tab-playground", "playground-panel", "PDDL playground") }
                </nav>
                <div id="robots-panel" role="tabpanel" aria-labelledby="tab-robots" hidden={self.tab != Tab::Robots}>
                    { view::page(&self.model, link) }
                </div>
                <div id="playground-panel" role="tabpanel" aria-labelledby="tab-playground" hidden={self.tab != Tab::Playground}>
                    <Playground {engine} {fragment} active={self.tab == Tab::Playground}/>
                </div>
            </>
        }
    }
}

/// Puts `text` in the address bar's fragment, without a new history entry.
pub(crate) fn set_fragment(text: &str) {
    let Some(window) = web_sys::window() else { return };
    if let Ok(history) = window.history() {
        // A page whose URL cannot change (e.g. a test frame) still works; only the link is stale.
        let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{text}")));
    }
}

/// Offers `text` as a file named `name`.
pub(crate) fn download(name: &str, text: &str) -> Result<(), String> {
    let e = |e: JsValue| format!("{e:?}");
    let document = gloo::utils::document();
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type("text/plain");
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options).map_err(e)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(e)?;
    let a: web_sys::HtmlAnchorElement = document.create_element("a").map_err(e)?.unchecked_into();
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url).map_err(e)
}

/// Starts the page in `<body>`, with the scenario of the URL fragment.
#[wasm_bindgen]
pub fn run_app() {
    console_error_panic_hook_set();
    let fragment = web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default();
    let root = gloo::utils::document().get_element_by_id("app").unwrap_or_else(|| gloo::utils::body().into());
    yew::Renderer::<App>::with_root_and_props(root, AppProps { engine: EngineKind::Worker, fragment })
        .render();
}

fn console_error_panic_hook_set() {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&JsValue::from_str(&format!("Courtesy panicked: {info}")));
    }));
}
