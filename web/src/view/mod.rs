//! Drawing the [`Model`]: the header (world, seed, estimator), the map and its editor, the
//! robots, the step controls, the three policies side by side, the cost chart, "why this plan"
//! and export. Each part is a function of the model; user actions become [`Msg`]s.

mod chart;
mod icons;
mod map;
mod panels;

use crate::app::App;
use crate::model::{Model, Msg, Notice};
use yew::html::Scope;
use yew::prelude::*;

/// The whole page.
pub fn page(model: &Model, link: &Scope<App>) -> Html {
    // Judged once a render (the map re-renders on every pointer move of a drag).
    let lesson = model.lesson();
    let focus: &[String] = lesson.as_ref().and_then(|(_, _, o)| o.as_ref()).map_or(&[], |o| &o.focus);
    html! {
        <div class="courtesy" data-steps={model.steps.len().to_string()}
            data-busy={(model.busy.is_some() || model.loading > 0).to_string()}>
            { panels::header(model, link) }
            { panels::lesson(model, link, lesson.as_ref()) }
            <div class="top">
                <section class="map-area">
                    { panels::map_tabs(model, link) }
                    { map::map(model, link, focus) }
                    { map::legend(model) }
                    { notice(model, link) }
                    { panels::editor(model, link) }
                </section>
                <section class="side">
                    { panels::robots(model, link) }
                    { panels::stepper(model, link) }
                    { chart::cumulative_cost(model) }
                </section>
            </div>
            { panels::policies(model, link) }
            { panels::why(model, link, focus) }
            { panels::export(model, link) }
        </div>
    }
}

fn notice(model: &Model, link: &Scope<App>) -> Html {
    let Some(n) = &model.notice else {
        return html! { <div id="notice" class="notice empty" aria-live="polite"></div> };
    };
    let (class, text) = match n {
        Notice::Error(t) => ("notice error", t),
        Notice::Info(t) => ("notice info", t),
    };
    html! {
        <div id="notice" class={class} role="alert" aria-live="polite">
            <span>{ text }</span>
            <button class="dismiss" aria-label="dismiss" onclick={link.callback(|_| Msg::Dismiss)}>{ "×" }</button>
        </div>
    }
}
