//! The playground's tab: two editors (domain, problem) that underline an error where it is, the
//! search and heuristic, Plan and Stop, the plan with its per-step costs and the facts each step
//! adds and deletes, a plan to validate, download and share.
//!
//! Plans are made in a worker of the playground's own (`worker.js?playground`), started on the first
//! request: Stop ends it, and the next request starts another, since a search cannot be
//! interrupted from outside the worker it runs in. A worker that failed is replaced too.

use super::examples::EXAMPLES;
use super::link;
use super::{
    handle, span_of, state_after, Counters, Located, Planned, PlayRequest, PlayResponse, Stage, TaskText,
    Which,
};
use crate::app::EngineKind;
use crate::worker_port::WorkerPort;
use courtesy_planner::{Algorithm, HeuristicKind};
use std::rc::Rc;
use wasm_bindgen::JsCast;
use yew::prelude::*;

/// The searches on offer, with their names in the menu.
const ALGORITHMS: [(Algorithm, &str); 3] = [
    (Algorithm::Astar, "A* (optimal with an admissible heuristic)"),
    (Algorithm::Gbfs, "greedy best-first"),
    (Algorithm::LazyGbfs, "lazy greedy best-first"),
];

/// The heuristics on offer.
const HEURISTICS: [(HeuristicKind, &str); 4] = [
    (HeuristicKind::FF, "h_FF"),
    (HeuristicKind::Add, "h_add"),
    (HeuristicKind::Max, "h_max (admissible)"),
    (HeuristicKind::Blind, "blind (admissible)"),
];

/// The tab's properties.
#[derive(Debug, Clone, PartialEq, Properties)]
pub struct PlaygroundProps {
    /// Where plans are made.
    pub engine: EngineKind,
    /// A playground link's fragment to open (empty: the first example).
    #[prop_or_default]
    pub fragment: String,
    /// Whether the tab is shown (a hidden tab's link is no longer in the address bar).
    #[prop_or(true)]
    pub active: bool,
}

/// What happens in the tab.
pub enum PlayMsg {
    /// A text was edited.
    Edit(Which, String),
    /// An example was chosen.
    Example(usize),
    /// A search was chosen.
    Algorithm(Algorithm),
    /// A heuristic was chosen.
    Heuristic(HeuristicKind),
    /// Plan the task.
    Plan,
    /// Validate the plan text.
    Validate,
    /// Stop the running search.
    Stop,
    /// The worker answered.
    Answer(PlayResponse),
    /// Show the state after this many steps.
    Cursor(usize),
    /// Offer the plan as a file.
    Download,
    /// Copy the found plan into the plan to validate.
    UsePlan,
    /// Put the task in the address bar.
    Share,
    /// A file was read into a text.
    Opened(Which, Result<String, String>),
}

/// What is being worked on.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Work {
    Planning { stage: Stage, counters: Counters },
    Validating,
}

/// The playground tab.
pub struct Playground {
    task: TaskText,
    plan_text: String,
    algorithm: Algorithm,
    heuristic: HeuristicKind,
    example: Option<usize>,
    work: Option<Work>,
    /// The last Plan's answer.
    planned: Option<PlayResponse>,
    /// The options the last plan was made with.
    planned_with: Option<(Algorithm, HeuristicKind)>,
    /// The last Validate's answer.
    validation: Option<PlayResponse>,
    /// The error underlined in its text.
    error: Option<Located>,
    cursor: usize,
    /// Answers shown so far (plans, verdicts, errors): tests wait for the next.
    answers: u64,
    /// Whether the last search was stopped by the user.
    stopped: bool,
    worker: Option<WorkerPort>,
    notice: Option<String>,
    shared: Option<String>,
    backdrops: [NodeRef; 3],
    areas: [NodeRef; 3],
    /// Scroll the underlined error into view after the next render.
    reveal: bool,
}

impl Playground {
    fn send(&mut self, ctx: &Context<Self>, request: PlayRequest) {
        match ctx.props().engine {
            EngineKind::Inline => {
                let link = ctx.link().clone();
                gloo::timers::callback::Timeout::new(0, move || {
                    let l = link.clone();
                    handle(request, Rc::new(move |r| l.send_message(PlayMsg::Answer(r))));
                })
                .forget();
            }
            EngineKind::Worker => {
                if self.worker.is_none() {
                    match start_worker(ctx.link()) {
                        Ok(w) => self.worker = Some(w),
                        Err(e) => {
                            return ctx
                                .link()
                                .send_message(PlayMsg::Answer(PlayResponse::Failed { error: e }))
                        }
                    }
                }
                let port = self.worker.as_ref().expect("started");
                if let Err(error) = port.post(&request) {
                    ctx.link().send_message(PlayMsg::Answer(PlayResponse::Failed {
                        error: format!("the request did not reach the playground's worker: {error}"),
                    }));
                }
            }
        }
    }

    fn answer(&mut self, r: PlayResponse) {
        match (&r, self.work) {
            (PlayResponse::Progress { stage, counters }, Some(Work::Planning { .. })) => {
                self.work = Some(Work::Planning { stage: *stage, counters: *counters });
                return;
            }
            // Nothing asked for it: a stopped search's last word.
            (_, None) | (PlayResponse::Progress { .. }, _) => return,
            _ => {}
        }
        if matches!(r, PlayResponse::Failed { .. }) {
            // A worker that failed may not answer again: the next request starts another.
            self.worker = None;
        }
        let validating = self.work == Some(Work::Validating);
        self.work = None;
        self.answers += 1;
        self.error = match &r {
            PlayResponse::Located(e) => Some(e.clone()),
            _ => None,
        };
        self.reveal = self.error.is_some();
        if validating {
            self.validation = Some(r);
        } else {
            self.cursor = 0;
            self.planned = Some(r);
        }
    }

    fn plan(&self) -> Option<&Planned> {
        match &self.planned {
            Some(PlayResponse::Planned(p)) => Some(p),
            _ => None,
        }
    }
}

fn start_worker(link: &yew::html::Scope<Playground>) -> Result<WorkerPort, String> {
    let l = link.clone();
    let answer = move |r: Result<PlayResponse, String>| {
        l.send_message(PlayMsg::Answer(r.unwrap_or_else(|error| PlayResponse::Failed { error })))
    };
    WorkerPort::start("worker.js?playground", "the playground's worker", answer)
}

impl Component for Playground {
    type Message = PlayMsg;
    type Properties = PlaygroundProps;

    fn create(ctx: &Context<Self>) -> Self {
        let mut p = Playground {
            task: EXAMPLES[0].task(),
            plan_text: String::new(),
            algorithm: Algorithm::Astar,
            heuristic: HeuristicKind::FF,
            example: Some(0),
            work: None,
            planned: None,
            planned_with: None,
            validation: None,
            error: None,
            cursor: 0,
            answers: 0,
            stopped: false,
            worker: None,
            notice: None,
            shared: None,
            backdrops: Default::default(),
            areas: Default::default(),
            reveal: false,
        };
        let fragment = ctx.props().fragment.trim_start_matches('#');
        if link::is_playground(fragment) {
            match link::decode(fragment) {
                Ok(shared) => {
                    p.algorithm = shared.algorithm;
                    p.heuristic = shared.heuristic;
                    if let Some(task) = shared.task {
                        p.task = task;
                        p.example = None;
                    }
                }
                Err(e) => p.notice = Some(format!("The link's task was not loaded: {e}")),
            }
        }
        p
    }

    fn update(&mut self, ctx: &Context<Self>, msg: PlayMsg) -> bool {
        match msg {
            PlayMsg::Edit(which, text) => {
                match which {
                    Which::Domain => self.task.domain = text,
                    Which::Problem => self.task.problem = text,
                    Which::Plan => self.plan_text = text,
                }
                if which != Which::Plan {
                    self.example = None;
                }
                // The underline no longer points at what it named.
                if self.error.as_ref().is_some_and(|e| e.which == which) {
                    self.error = None;
                }
                self.shared = None;
            }
            PlayMsg::Example(i) => {
                if let Some(e) = EXAMPLES.get(i) {
                    self.task = e.task();
                    self.example = Some(i);
                    self.error = None;
                    self.shared = None;
                }
            }
            PlayMsg::Algorithm(a) => {
                self.algorithm = a;
                self.shared = None;
            }
            PlayMsg::Heuristic(h) => {
                self.heuristic = h;
                self.shared = None;
            }
            PlayMsg::Plan => {
                if self.work.is_some() {
                    return false;
                }
                self.work = Some(Work::Planning { stage: Stage::Grounding, counters: Counters::default() });
                self.planned_with = Some((self.algorithm, self.heuristic));
                self.notice = None;
                self.stopped = false;
                let request = PlayRequest::Plan {
                    task: self.task.clone(),
                    algorithm: self.algorithm,
                    heuristic: self.heuristic,
                };
                self.send(ctx, request);
            }
            PlayMsg::Validate => {
                if self.work.is_some() {
                    return false;
                }
                self.work = Some(Work::Validating);
                let request = PlayRequest::Validate { task: self.task.clone(), plan: self.plan_text.clone() };
                self.send(ctx, request);
            }
            PlayMsg::Stop => {
                let Some(Work::Planning { counters, .. }) = self.work else { return false };
                // Ending the worker ends its search; the next Plan starts a fresh one.
                self.worker = None;
                self.work = None;
                self.stopped = true;
                self.planned =
                    Some(PlayResponse::NoPlan { reason: "stopped before a plan was found".into(), counters });
            }
            PlayMsg::Answer(r) => self.answer(r),
            PlayMsg::Cursor(k) => self.cursor = k.min(self.plan().map_or(0, |p| p.steps.len())),
            PlayMsg::Download => {
                if let Some(p) = self.plan() {
                    if let Err(e) = crate::app::download("plan.ipc", &p.ipc) {
                        self.notice = Some(format!("the plan was not offered: {e}"));
                    }
                }
            }
            PlayMsg::UsePlan => {
                if let Some(p) = self.plan() {
                    self.plan_text = p.ipc.clone();
                    self.validation = None;
                    if self.error.as_ref().is_some_and(|e| e.which == Which::Plan) {
                        self.error = None;
                    }
                }
            }
            PlayMsg::Share => match link::encode(&self.task, self.algorithm, self.heuristic) {
                Ok(text) => {
                    crate::app::set_fragment(&text);
                    let href = web_sys::window().and_then(|w| w.location().href().ok()).unwrap_or_default();
                    self.shared = Some(href);
                    self.notice = None;
                }
                Err(e) => self.notice = Some(e),
            },
            PlayMsg::Opened(which, Ok(text)) => {
                // Lines as the editor breaks them, so that an error's line is the one shown.
                let text = text.replace("\r\n", "\n").replace('\r', "\n");
                return Component::update(self, ctx, PlayMsg::Edit(which, text));
            }
            PlayMsg::Opened(which, Err(e)) => {
                self.notice = Some(format!("{} was not read: {e}", which.file()))
            }
        }
        true
    }

    fn changed(&mut self, ctx: &Context<Self>, _old: &PlaygroundProps) -> bool {
        if !ctx.props().active {
            self.shared = None;
        }
        true
    }

    fn rendered(&mut self, _ctx: &Context<Self>, _first: bool) {
        if !std::mem::take(&mut self.reveal) {
            return;
        }
        let Some(which) = self.error.as_ref().map(|e| e.which) else { return };
        let (Some(pre), Some(area)) = (
            self.backdrops[which as usize].cast::<web_sys::HtmlElement>(),
            self.areas[which as usize].cast::<web_sys::HtmlElement>(),
        ) else {
            return;
        };
        let Ok(Some(mark)) = pre.query_selector("mark") else { return };
        let mark: web_sys::HtmlElement = mark.unchecked_into();
        // The underline in the middle of the editor, and the backdrop scrolled with the text.
        area.set_scroll_top((mark.offset_top() - area.client_height() / 2).max(0));
        area.set_scroll_left((mark.offset_left() - area.client_width() / 3).max(0));
        pre.set_scroll_top(area.scroll_top());
        pre.set_scroll_left(area.scroll_left());
    }

    fn view(&self, ctx: &Context<Self>) -> Html {
        let link = ctx.link();
        let running = self.work.is_some();
        html! {
            <div class="playground" data-busy={running.to_string()} data-answers={self.answers.to_string()}>
                <p class="hint">{ "Plan any PDDL task with the planner the robots use, in your browser. \
                    The same search and heuristic give the same plan and cost as " }
                    <code>{ "courtesy plan --search … --heuristic …" }</code>{ "." }</p>
                { self.controls(link, running) }
                { self.notice.as_ref().map(|n| html! { <p id="play-notice" class="notice error" role="alert">{ n }</p> }) }
                { self.shared.as_ref().map(|href| html! {
                    <p class="hint">{ "The address bar now holds this task: " }
                        <input id="play-link" readonly=true aria-label="link to this task" value={href.clone()}/></p>
                }) }
                <div class="editors">
                    { self.editor(link, Which::Domain, "Domain", &self.task.domain) }
                    { self.editor(link, Which::Problem, "Problem", &self.task.problem) }
                </div>
                { self.status() }
                { self.result(link) }
                { self.validator(link, running) }
            </div>
        }
    }
}

impl Playground {
    fn controls(&self, link: &yew::html::Scope<Playground>, running: bool) -> Html {
        let on_example = link.batch_callback(|e: Event| {
            let v = e.target_unchecked_into::<web_sys::HtmlSelectElement>().value();
            v.parse::<usize>().ok().map(PlayMsg::Example)
        });
        let on_search = link.batch_callback(|e: Event| {
            let v = e.target_unchecked_into::<web_sys::HtmlSelectElement>().value();
            v.parse::<Algorithm>().ok().map(PlayMsg::Algorithm)
        });
        let on_heuristic = link.batch_callback(|e: Event| {
            let v = e.target_unchecked_into::<web_sys::HtmlSelectElement>().value();
            v.parse::<HeuristicKind>().ok().map(PlayMsg::Heuristic)
        });
        html! {
            <div class="panel play-controls">
                <label>{ "Example " }
                    <select id="play-example" onchange={on_example} disabled={running}>
                        <option value="" selected={self.example.is_none()} disabled=true>{ "your own task" }</option>
                        { for EXAMPLES.iter().enumerate().map(|(i, e)| html! {
                            <option value={i.to_string()} selected={self.example == Some(i)}>{ e.name }</option>
                        }) }
                    </select>
                </label>
                <label>{ " Search " }
                    <select id="play-search" onchange={on_search}>
                        { for ALGORITHMS.iter().map(|(a, name)| html! {
                            <option value={a.name()} selected={self.algorithm == *a}>{ *name }</option>
                        }) }
                    </select>
                </label>
                <label>{ " Heuristic " }
                    <select id="play-heuristic" onchange={on_heuristic}>
                        { for HEURISTICS.iter().map(|(h, name)| html! {
                            <option value={h.name()} selected={self.heuristic == *h}>{ *name }</option>
                        }) }
                    </select>
                </label>
                <button id="play-run" onclick={link.callback(|_| PlayMsg::Plan)} disabled={running}>{ "Plan" }</button>
                <button id="play-stop" onclick={link.callback(|_| PlayMsg::Stop)}
                    disabled={!matches!(self.work, Some(Work::Planning { .. }))}>{ "Stop" }</button>
                <button id="play-share" onclick={link.callback(|_| PlayMsg::Share)}>{ "Share by link" }</button>
            </div>
        }
    }

    fn editor(&self, link: &yew::html::Scope<Playground>, which: Which, title: &str, text: &str) -> Html {
        let id = match which {
            Which::Domain => "play-domain",
            Which::Problem => "play-problem",
            Which::Plan => "play-plan",
        };
        let backdrop = self.backdrops[which as usize].clone();
        let area = self.areas[which as usize].clone();
        let error_id = format!("{id}-error");
        let oninput = link.callback(move |e: InputEvent| {
            PlayMsg::Edit(which, e.target_unchecked_into::<web_sys::HtmlTextAreaElement>().value())
        });
        let b = backdrop.clone();
        // The backdrop under the text scrolls with it, so the underline stays under its text.
        let onscroll = Callback::from(move |e: Event| {
            let area = e.target_unchecked_into::<web_sys::HtmlTextAreaElement>();
            if let Some(pre) = b.cast::<web_sys::HtmlElement>() {
                pre.set_scroll_top(area.scroll_top());
                pre.set_scroll_left(area.scroll_left());
            }
        });
        let onchange_file = {
            let link = link.clone();
            Callback::from(move |e: Event| {
                let input = e.target_unchecked_into::<web_sys::HtmlInputElement>();
                let Some(file) = input.files().and_then(|f| f.get(0)) else { return };
                let link = link.clone();
                wasm_bindgen_futures::spawn_local(async move {
                    let read = wasm_bindgen_futures::JsFuture::from(file.text()).await;
                    let text = read.map(|v| v.as_string().unwrap_or_default()).map_err(|e| format!("{e:?}"));
                    link.send_message(PlayMsg::Opened(which, text));
                });
            })
        };
        let error = self.error.as_ref().filter(|e| e.which == which);
        let marked = match error {
            Some(e) => {
                let r = span_of(text, e.line, e.column, e.width);
                let under = if r.is_empty() { " " } else { &text[r.clone()] };
                html! { <>{ &text[..r.start] }<mark class="error-span">{ under }</mark>{ &text[r.end..] }</> }
            }
            None => html! { text },
        };
        let rows = if which == Which::Plan { "8" } else { "18" };
        html! {
            <div class="editor panel">
                <div class="editor-head">
                    <label for={id}><strong>{ title }</strong></label>
                    if which != Which::Plan {
                        <label class="open">{ "Open a file… " }
                            <input type="file" accept=".pddl,.txt,text/plain" onchange={onchange_file}
                                aria-label={format!("open a {} file", title.to_lowercase())}/></label>
                    }
                </div>
                if let Some(e) = error {
                    <p id={error_id.clone()} class="play-error notice error" role="alert" data-which={format!("{which:?}").to_lowercase()}
                        data-line={e.line.to_string()} data-column={e.column.to_string()}>{ e.said() }</p>
                }
                <div class="editor-box">
                    <pre class="backdrop" ref={backdrop} aria-hidden="true">{ marked }{ "\n" }</pre>
                    <textarea id={id} ref={area} rows={rows} spellcheck="false" autocomplete="off" wrap="off"
                        aria-invalid={error.is_some().to_string()} aria-describedby={error.is_some().then_some(error_id)}
                        value={text.to_string()} {oninput} {onscroll}/>
                </div>
            </div>
        }
    }

    fn status(&self) -> Html {
        let (state, text) = match (&self.work, &self.planned) {
            (Some(Work::Planning { stage: Stage::Grounding, .. }), _) => {
                ("running", "Grounding…".to_string())
            }
            (Some(Work::Planning { stage: Stage::Searching, counters }), _) => (
                "running",
                format!(
                    "Searching… {} states expanded, {} generated, {:.1} s",
                    thousands(counters.expanded),
                    thousands(counters.generated),
                    counters.ms / 1e3
                ),
            ),
            (Some(Work::Validating), _) => ("running", "Validating…".to_string()),
            (None, Some(_)) if self.stopped => ("stopped", "Stopped.".into()),
            (None, Some(_)) => ("done", String::new()),
            (None, None) => ("idle", "Choose an example or paste a domain and a problem, then Plan.".into()),
        };
        let expanded = match (&self.work, &self.planned) {
            (Some(Work::Planning { counters, .. }), _)
            | (None, Some(PlayResponse::NoPlan { counters, .. })) => counters.expanded,
            (None, Some(PlayResponse::Planned(p))) => p.stats.expanded,
            _ => 0,
        };
        html! {
            <p id="play-status" class="hint" aria-live="polite" aria-busy={self.work.is_some().to_string()} data-state={state} data-expanded={expanded.to_string()}>{ text }</p>
        }
    }

    fn result(&self, link: &yew::html::Scope<Playground>) -> Html {
        let with = self
            .planned_with
            .map_or(String::new(), |(a, h)| format!(" (--search {} --heuristic {})", a.name(), h.name()));
        match &self.planned {
            None | Some(PlayResponse::Located(_)) => html! {},
            Some(PlayResponse::Planned(p)) => self.planned_view(link, p, &with),
            Some(PlayResponse::NoPlan { reason, counters }) => html! {
                <div id="play-result" class="panel" data-outcome="no-plan">
                    <p>{ format!("No plan{with}: {reason}, after {} states expanded in {:.1} s.",
                        thousands(counters.expanded), counters.ms / 1e3) }</p>
                </div>
            },
            Some(PlayResponse::Failed { error }) => html! {
                <div id="play-result" class="panel" data-outcome="failed"><p class="notice error">{ error }</p></div>
            },
            // Verdicts go to the validator, progress to the status line.
            Some(_) => html! {},
        }
    }

    fn planned_view(&self, link: &yew::html::Scope<Playground>, p: &Planned, with: &str) -> Html {
        let n = p.steps.len();
        let k = self.cursor.min(n);
        let state = state_after(&p.init, &p.steps, k);
        let at = if k == 0 {
            "The initial state".to_string()
        } else {
            format!("After step {k}, {}", p.steps[k - 1].action)
        };
        html! {
            <div id="play-result" class="panel" data-outcome="plan" data-cost={p.cost.to_string()} data-steps={n.to_string()}>
                <p><strong>{ format!("A plan of {n} steps, cost {}", p.cost) }</strong>{ with }
                    <span class="hint">{ format!(" — {} facts, {} operators; grounding {:.0} ms, search {:.0} ms, {} states expanded",
                        thousands(p.facts as u64), thousands(p.operators as u64), p.ground_ms, p.stats.ms, thousands(p.stats.expanded)) }</span></p>
                <p>
                    <button id="play-download" onclick={link.callback(|_| PlayMsg::Download)}>{ "Download the plan (IPC format)" }</button>
                    <button id="play-use" onclick={link.callback(|_| PlayMsg::UsePlan)}>{ "Validate this plan" }</button>
                </p>
                <div class="scrolls">
                    <table id="play-steps">
                        <thead><tr><th>{ "#" }</th><th>{ "action" }</th><th>{ "cost" }</th><th>{ "adds" }</th><th>{ "deletes" }</th></tr></thead>
                        <tbody>
                            { for p.steps.iter().enumerate().map(|(i, s)| {
                                let row = i + 1;
                                html! {
                                    <tr class={classes!((row == k).then_some("current"))}
                                        aria-current={(row == k).then_some("step")} onclick={link.callback(move |_| PlayMsg::Cursor(row))}>
                                        <td>{ row }</td><td><code>{ &s.action }</code></td><td>{ s.cost }</td>
                                        <td class="adds">{ s.adds.join(" ") }</td><td class="deletes">{ s.deletes.join(" ") }</td>
                                    </tr>
                                }
                            }) }
                        </tbody>
                    </table>
                </div>
                <div class="stepper">
                    <button id="play-prev" aria-label="previous step" disabled={k == 0}
                        onclick={link.callback(move |_| PlayMsg::Cursor(k.saturating_sub(1)))}>{ "◀" }</button>
                    <button id="play-next" aria-label="next step" disabled={k >= n}
                        onclick={link.callback(move |_| PlayMsg::Cursor(k + 1))}>{ "▶" }</button>
                    <span id="play-at" data-step={k.to_string()}>{ format!(" {at}: {} facts true", state.len()) }</span>
                </div>
                <ul id="play-state" class="facts">
                    { for state.iter().map(|(f, new)| html! {
                        <li class={classes!(new.then_some("added"))}>{ f }{ new.then_some(" (just added)") }</li>
                    }) }
                </ul>
            </div>
        }
    }

    fn validator(&self, link: &yew::html::Scope<Playground>, running: bool) -> Html {
        let verdict = match &self.validation {
            Some(PlayResponse::Valid { cost, steps }) => html! {
                <p id="play-validation" class="notice info" data-valid="true">{ format!("Valid: {steps} steps, cost {cost}.") }</p>
            },
            Some(PlayResponse::NotChecked { reason }) => html! {
                <p id="play-validation" class="notice error" data-valid="unknown">{ format!("Not checked: {reason}") }</p>
            },
            Some(PlayResponse::Invalid { step, reason, .. }) => html! {
                <p id="play-validation" class="notice error" data-valid="false"
                    data-step={step.map_or(String::new(), |s| s.to_string())}>{ format!("Not valid: {reason}") }</p>
            },
            Some(PlayResponse::Located(e)) if e.which != Which::Plan => html! {
                <p id="play-validation" class="notice error" data-valid="false">{ format!("The task does not read: {}", e.said()) }</p>
            },
            Some(PlayResponse::Failed { error }) => html! {
                <p id="play-validation" class="notice error" data-valid="false">{ error }</p>
            },
            _ => html! {},
        };
        html! {
            <section class="validate">
                <h3>{ "Validate a plan" }</h3>
                <p class="hint">{ "Paste a plan in IPC format, one (action arg …) per line; it is checked step by step against the lifted task." }</p>
                { self.editor(link, Which::Plan, "Plan", &self.plan_text) }
                <button id="play-validate" onclick={link.callback(|_| PlayMsg::Validate)} disabled={running}>{ "Validate" }</button>
                { verdict }
            </section>
        }
    }
}

/// `1234567` as `1,234,567`.
fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn counts_are_grouped_by_thousands() {
        assert_eq!(super::thousands(0), "0");
        assert_eq!(super::thousands(999), "999");
        assert_eq!(super::thousands(1_234_567), "1,234,567");
    }
}
