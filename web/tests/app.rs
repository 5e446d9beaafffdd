//! The page in a browser (`wasm-pack test --headless --chrome web`): the app mounted with the
//! engine on the page's thread, driven by DOM events as a user would, checked against
//! `courtesy-core` run directly in the same wasm.

#![cfg(target_arch = "wasm32")]

use courtesy_core::{EstimatorKind, PolicyKind, SamplingOptions, Scenario, Session, Task, WorldKind};
use courtesy_web::app::{App, AppProps, EngineKind};
use courtesy_web::lessons::LESSONS;
use gloo_timers::future::TimeoutFuture;
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{
    Element, HtmlElement, HtmlInputElement, HtmlSelectElement, KeyboardEvent, KeyboardEventInit, MouseEvent,
    MouseEventInit,
};

wasm_bindgen_test_configure!(run_in_browser);

fn document() -> web_sys::Document {
    gloo_utils::document()
}

/// Mounts the app for `fragment` in a fresh element and waits until it is idle.
async fn mount(fragment: &str) -> Element {
    let host = document().create_element("div").unwrap();
    document().body().unwrap().append_child(&host).unwrap();
    yew::Renderer::<App>::with_root_and_props(
        host.clone(),
        AppProps { engine: EngineKind::Inline, fragment: fragment.into() },
    )
    .render();
    idle(&host, None).await;
    host
}

fn root(host: &Element) -> Element {
    host.query_selector(".courtesy").unwrap().expect("the app rendered")
}

/// Waits (up to two minutes) for the app to be idle, with `steps` steps if given.
async fn idle(host: &Element, steps: Option<usize>) {
    for _ in 0..6000 {
        TimeoutFuture::new(20).await;
        let Ok(Some(r)) = host.query_selector(".courtesy") else { continue };
        let ready = r.get_attribute("data-busy").as_deref() == Some("false");
        let n: usize = r.get_attribute("data-steps").and_then(|s| s.parse().ok()).unwrap_or(0);
        if ready && steps.is_none_or(|s| s == n) {
            return;
        }
    }
    panic!("the app did not settle");
}

fn find(host: &Element, css: &str) -> Element {
    host.query_selector(css).unwrap().unwrap_or_else(|| panic!("no `{css}`"))
}

fn click(host: &Element, css: &str) {
    find(host, css).unchecked_into::<HtmlElement>().click();
}

fn mouse(host: &Element, css: &str, kind: &str) {
    let init = MouseEventInit::new();
    init.set_bubbles(true);
    let e = MouseEvent::new_with_mouse_event_init_dict(kind, &init).unwrap();
    find(host, css).dispatch_event(&e).unwrap();
}

fn key(host: &Element, css: &str, k: &str) {
    let init = KeyboardEventInit::new();
    init.set_bubbles(true);
    init.set_key(k);
    let e = KeyboardEvent::new_with_keyboard_event_init_dict("keydown", &init).unwrap();
    find(host, css).dispatch_event(&e).unwrap();
}

fn set_select(host: &Element, css: &str, value: &str) {
    let s: HtmlSelectElement = find(host, css).unchecked_into();
    s.set_value(value);
    let init = web_sys::EventInit::new();
    init.set_bubbles(true);
    s.dispatch_event(&web_sys::Event::new_with_event_init_dict("change", &init).unwrap()).unwrap();
}

fn scenario_text(host: &Element) -> String {
    find(host, "#scenario-text").unchecked_into::<HtmlInputElement>().value()
}

fn text(host: &Element, css: &str) -> String {
    find(host, css).text_content().unwrap_or_default()
}

async fn settle_render() {
    TimeoutFuture::new(30).await;
}

#[wasm_bindgen_test]
async fn the_restaurant_is_drawn_with_three_policies() {
    let host = mount("w=restaurant&s=1").await;
    let fixtures = host.query_selector_all("#map [data-fixture]").unwrap().length();
    assert!(fixtures >= 8, "{fixtures} fixtures drawn");
    assert_eq!(host.query_selector_all("#map [data-robot]").unwrap().length(), 3);
    assert_eq!(host.query_selector_all(".policy").unwrap().length(), 3);
    assert!(scenario_text(&host).starts_with("w=restaurant&s=1&r=cook.server.cleaner"));
    assert_eq!(find(&host, "#lesson").get_attribute("data-lesson").as_deref(), Some(""), "no lesson");
}

/// Waits (up to a minute) until the page shows the scenario `fragment`.
async fn showing(host: &Element, fragment: &str) {
    for _ in 0..3000 {
        if scenario_text(host) == fragment {
            return;
        }
        TimeoutFuture::new(20).await;
    }
    panic!("the page never showed {fragment}: it shows {}", scenario_text(host));
}

/// The lesson shown holds what it narrates, and the map highlights what moved apart.
fn lesson_shown_holds(host: &Element, id: &str) {
    let panel = find(host, "#lesson");
    assert_eq!(panel.get_attribute("data-lesson").as_deref(), Some(id));
    assert_eq!(panel.get_attribute("data-holds").as_deref(), Some("true"), "{}", text(host, "#lesson"));
    assert!(host.query_selector("#map .object.lesson-focus").unwrap().is_some(), "nothing highlighted");
}

#[wasm_bindgen_test]
async fn the_page_opens_on_the_first_lesson_and_the_menu_opens_the_others() {
    let host = mount("").await;
    assert_eq!(scenario_text(&host), LESSONS[0].fragment);
    assert_eq!(root(&host).get_attribute("data-steps").as_deref(), Some("1"));
    lesson_shown_holds(&host, LESSONS[0].id);
    let home = LESSONS.iter().position(|l| l.fragment.starts_with("w=home")).unwrap();
    set_select(&host, "#lessons", &home.to_string());
    showing(&host, LESSONS[home].fragment).await;
    idle(&host, Some(LESSONS[home].steps())).await;
    lesson_shown_holds(&host, LESSONS[home].id);
    click(&host, "#next-lesson");
    showing(&host, LESSONS[home + 1].fragment).await;
    idle(&host, Some(LESSONS[home + 1].steps())).await;
    lesson_shown_holds(&host, LESSONS[home + 1].id);
}

#[wasm_bindgen_test]
async fn a_fixture_moves_by_keyboard_and_a_bad_edit_is_explained() {
    let host = mount("w=restaurant&s=2").await;
    mouse(&host, "[data-fixture=\"counter\"] rect", "mousedown");
    mouse(&host, "#map", "mouseup");
    settle_render().await;
    assert!(text(&host, "#selection").contains("counter"));
    key(&host, "#map", "ArrowDown");
    idle(&host, None).await;
    assert!(scenario_text(&host).contains("e=mvf:counter:"), "{}", scenario_text(&host));
    mouse(&host, "[data-fixture=\"stove\"] rect", "mousedown");
    mouse(&host, "#map", "mouseup");
    settle_render().await;
    click(&host, "#remove-selected");
    settle_render().await;
    let notice = text(&host, "#notice");
    assert!(notice.contains("stove"), "{notice}");
    // The app goes on: the stove is still there and the link has one edit.
    assert!(host.query_selector("[data-fixture=\"stove\"]").unwrap().is_some());
    assert_eq!(scenario_text(&host).matches("mvf:").count(), 1);
}

#[wasm_bindgen_test]
async fn a_selected_robot_shows_what_it_reaches() {
    let host = mount("w=restaurant&s=2").await;
    assert_eq!(host.query_selector_all("#map rect.reach").unwrap().length(), 0);
    mouse(&host, "[data-robot=\"cleaner\"]", "mousedown");
    mouse(&host, "#map", "mouseup");
    settle_render().await;
    let world = Scenario::new(WorldKind::Restaurant, 2).world().unwrap();
    let reach = &world.robot("cleaner").unwrap().reach;
    assert_eq!(host.query_selector_all("#map rect.reach").unwrap().length() as usize, reach.len());
    for f in reach {
        assert!(host.query_selector(&format!("[data-fixture=\"{f}\"] rect.reach")).unwrap().is_some(), "{f}");
    }
    assert!(text(&host, "#selection .reach").contains(&reach.join(", ")));
}

#[wasm_bindgen_test]
async fn a_step_shows_the_plans_core_makes_and_undo_takes_it_back() {
    let host = mount("w=restaurant&s=3").await;
    set_select(&host, "#next-robot", "cook");
    set_select(&host, "#next-task", "1");
    settle_render().await;
    click(&host, "#step");
    idle(&host, Some(1)).await;

    let world = Scenario::new(WorldKind::Restaurant, 3).world().unwrap();
    let task: Task = world.responsibilities("cook").unwrap().tasks[1].0.clone();
    let robots = world.robot_ids();
    let mut session =
        Session::new(world, robots, &PolicyKind::ALL, EstimatorKind::Learned, SamplingOptions::default())
            .unwrap();
    let views = session.step(&task).unwrap();
    for (p, v) in PolicyKind::ALL.iter().zip(&views) {
        let shown =
            find(&host, &format!(".policy[data-policy=\"{p}\"] li.step")).get_attribute("data-cost").unwrap();
        assert_eq!(shown, format!("{:.1}", v.record.cost), "{p}");
    }
    assert_eq!(host.query_selector_all("#why tr.chosen").unwrap().length(), 1);
    assert!(root(&host).get_attribute("data-steps").as_deref() == Some("1"));
    assert!(scenario_text(&host).contains(&format!("t=cook:{}", task.id)));

    click(&host, "#undo");
    idle(&host, Some(0)).await;
    assert!(!scenario_text(&host).contains("t=cook"));
}

#[wasm_bindgen_test]
async fn the_home_steps_at_random_and_the_last_plan_plays_on_the_map() {
    let host = mount("w=home&s=4").await;
    assert_eq!(host.query_selector_all("#map [data-robot]").unwrap().length(), 2);
    click(&host, "#step-random");
    idle(&host, Some(1)).await;
    let before = text(&host, "#map-caption");
    assert!(before.contains("after step 1"), "{before}");
    click(&host, "#play");
    settle_render().await;
    assert!(text(&host, "#map-caption").contains("before the plan"), "{}", text(&host, "#map-caption"));
    // The animation ends by itself (one frame per action, then the world after the step).
    let actions =
        host.query_selector_all(".policy[data-policy=\"courteous\"] li.step ol.plan li").unwrap().length();
    for _ in 0..(actions + 5) * 30 {
        TimeoutFuture::new(20).await;
        if text(&host, "#map-caption").contains("after step 1") {
            return;
        }
    }
    panic!("the animation did not end: {}", text(&host, "#map-caption"));
}

/// Types `value` into the text area `css` as a user would (an `input` event).
fn type_into(host: &Element, css: &str, value: &str) {
    let t: web_sys::HtmlTextAreaElement = find(host, css).unchecked_into();
    t.set_value(value);
    let init = web_sys::EventInit::new();
    init.set_bubbles(true);
    t.dispatch_event(&web_sys::Event::new_with_event_init_dict("input", &init).unwrap()).unwrap();
}

/// Waits (up to a minute) for `css` to exist on the page.
async fn appears(host: &Element, css: &str) -> Element {
    for _ in 0..3000 {
        TimeoutFuture::new(20).await;
        if let Ok(Some(e)) = host.query_selector(css) {
            return e;
        }
    }
    panic!("`{css}` never appeared");
}

#[wasm_bindgen_test]
async fn the_playground_plans_steps_validates_and_locates_errors() {
    // A playground link opens the playground tab.
    let host = mount("play").await;
    assert_eq!(find(&host, "#tab-playground").get_attribute("aria-selected").as_deref(), Some("true"));
    assert!(find(&host, "#robots-panel").has_attribute("hidden"));
    // The first example is gripper's problem 1: the CLI's plan for it is the golden file.
    click(&host, "#play-run");
    let result = appears(&host, "#play-result[data-outcome=plan]").await;
    let golden = include_str!("../../tests/fixtures/golden/gripper-prob01.plan");
    assert_eq!(result.get_attribute("data-cost").as_deref(), Some("11"));
    assert_eq!(
        host.query_selector_all("#play-steps tbody tr").unwrap().length() as usize,
        golden.lines().count() - 1
    );
    // Stepping through: the first step adds what it carries.
    click(&host, "#play-next");
    settle_render().await;
    assert_eq!(find(&host, "#play-at").get_attribute("data-step").as_deref(), Some("1"));
    assert_eq!(text(&host, "#play-state li.added"), "(carry ball4 left) (just added)");
    // The found plan validates; a plan with a bad step says which and why.
    click(&host, "#play-use");
    settle_render().await;
    click(&host, "#play-validate");
    let v = appears(&host, "#play-validation").await;
    assert_eq!(v.get_attribute("data-valid").as_deref(), Some("true"), "{:?}", v.text_content());
    type_into(&host, "#play-plan", "(pick ball4 rooma left)\n(drop ball4 roomb left)\n");
    settle_render().await;
    click(&host, "#play-validate");
    let v = appears(&host, "#play-validation[data-valid=false]").await;
    assert_eq!(v.get_attribute("data-step").as_deref(), Some("2"), "{:?}", v.text_content());
    // A malformed domain: the error names its place and the editor underlines its text.
    type_into(&host, "#play-domain", include_str!("../../tests/fixtures/broken/wrong-arity.pddl"));
    settle_render().await;
    click(&host, "#play-run");
    let e = appears(&host, ".play-error[data-which=domain]").await;
    assert_eq!(
        (e.get_attribute("data-line").as_deref(), e.get_attribute("data-column").as_deref()),
        (Some("6"), Some("60"))
    );
    assert_eq!(text(&host, ".editor mark.error-span"), "(at ?i)");
    // Editing the text takes the stale underline away.
    type_into(&host, "#play-domain", include_str!("../../tests/ipc/gripper/domain.pddl"));
    settle_render().await;
    assert!(host.query_selector("mark.error-span").unwrap().is_none());
    // Back to the robots: their page is there, untouched.
    click(&host, "#tab-robots");
    settle_render().await;
    assert!(!find(&host, "#robots-panel").has_attribute("hidden"));
    idle(&host, None).await;
}
