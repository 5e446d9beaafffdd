//! The top-down map: rooms, doors, fixtures, objects with their states, robots. Drag a fixture
//! to move it, double-click the floor to add one, click to select; with the map focused, the
//! keyboard does the same (see the editor's hints).

use super::icons;
use crate::app::App;
use crate::labels;
use crate::model::{Model, Msg, Selection};
use crate::scene::Scene;
use courtesy_core::run::session::StepFrame;
use yew::html::Scope;
use yew::prelude::*;

/// The map's `id`, by which pointer positions are turned into metres.
pub const MAP_ID: &str = "map";

/// Robots' colours, in the world's robot order.
pub const ROBOT_COLOURS: [&str; 4] = ["#1b7f4c", "#7b3fb5", "#c2571a", "#1f5fa8"];

/// Robot `id`'s colour: its place among `robot_ids` (the world's order), grey if not among them.
fn robot_colour(robot_ids: &[String], id: &str) -> &'static str {
    robot_ids.iter().position(|x| x == id).map_or("#444", |i| ROBOT_COLOURS[i % ROBOT_COLOURS.len()])
}

/// The map's view box in metres, `(x, y, width, height)`: the rooms, and any label that could
/// only be squeezed in beyond them.
fn view_box(model: &Model, placed: &[labels::Placement]) -> (f64, f64, f64, f64) {
    let rooms = &model.world.layout.rooms;
    let (mut x0, mut y0, mut x1, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for r in rooms {
        (x0, y0, x1, y1) = (x0.min(r.min.x), y0.min(r.min.y), x1.max(r.max.x), y1.max(r.max.y));
    }
    for p in placed {
        (x0, y0, x1, y1) = (x0.min(p.rect.x0), y0.min(p.rect.y0), x1.max(p.rect.x1), y1.max(p.rect.y1));
    }
    (x0 - 0.4, y0 - 0.6, x1 - x0 + 0.8, y1 - y0 + 1.0)
}

/// Where a pointer event is on the map, in metres (the SVG keeps its aspect ratio, centred).
fn metres(e: &MouseEvent, vb: (f64, f64, f64, f64)) -> Option<(f64, f64)> {
    let el = gloo::utils::document().get_element_by_id(MAP_ID)?;
    let r = el.get_bounding_client_rect();
    let s = (r.width() / vb.2).min(r.height() / vb.3);
    if s <= 0.0 {
        return None;
    }
    let (ox, oy) = (r.left() + (r.width() - vb.2 * s) / 2.0, r.top() + (r.height() - vb.3 * s) / 2.0);
    Some((vb.0 + (e.client_x() as f64 - ox) / s, vb.1 + (e.client_y() as f64 - oy) / s))
}

/// The map, showing [`Model::shown_facts`]; the objects in `focus` (a lesson's) are highlighted.
pub fn map(model: &Model, link: &Scope<App>, focus: &[String]) -> Html {
    let facts = model.shown_facts();
    let scene = Scene::of(&facts);
    let dragged = model.drag.as_ref().map(|(name, p)| (name.as_str(), *p));
    let (blocks, room_names) = labels::blocks(&model.world, &scene, dragged);
    let placed = labels::place(&blocks, &room_names);
    let vb = view_box(model, &placed);
    let world = &model.world;
    let class_of: std::collections::HashMap<&str, &str> =
        world.objects.iter().map(|o| (o.name.as_str(), o.class.as_str())).collect();
    let on_move =
        link.batch_callback(move |e: MouseEvent| metres(&e, vb).map(|(x, y)| Msg::DragMove(x, y).into()));
    let dragging = model.drag.is_some();
    let on_up = link.batch_callback(move |_: MouseEvent| dragging.then_some(Msg::DragEnd.into()));
    let on_dbl =
        link.batch_callback(move |e: MouseEvent| metres(&e, vb).map(|(x, y)| Msg::AddFixtureAt(x, y).into()));
    let on_key = link.callback(|e: KeyboardEvent| {
        if matches!(
            e.key().as_str(),
            "ArrowLeft" | "ArrowRight" | "ArrowUp" | "ArrowDown" | "Delete" | "Backspace"
        ) {
            e.prevent_default();
        }
        Msg::Key { key: e.key(), shift: e.shift_key() }
    });
    let background = link.callback(|_: MouseEvent| Msg::Select(None));

    let rooms: Vec<Html> = world.layout.rooms.iter().map(|room| {
        html! {
            <g class="room">
                <rect x={room.min.x.to_string()} y={room.min.y.to_string()}
                    width={(room.max.x - room.min.x).to_string()} height={(room.max.y - room.min.y).to_string()}
                    fill="#ffffff" stroke="#333" stroke-width="0.08" onclick={background.clone()} />
                <text x={labels::room_name_at(room.min.x, room.max.y).0.to_string()} y={labels::room_name_at(room.min.x, room.max.y).1.to_string()}
                    class="room-name" font-size={labels::ROOM_FONT.to_string()} fill="#999">{ &room.name }</text>
            </g>
        }
    }).collect();
    let doors = world.layout.doors.iter().map(|d| {
        html! { <line x1={d.a.x.to_string()} y1={d.a.y.to_string()} x2={d.b.x.to_string()} y2={d.b.y.to_string()}
            stroke="#ffffff" stroke-width="0.12" /> }
    });
    let robot_ids = world.robot_ids();
    // A selected robot's reach is outlined in its colour.
    let reach: Option<(&[String], &str)> = match &model.selection {
        Some(Selection::Robot(id)) => {
            world.robot(id).ok().map(|r| (r.reach.as_slice(), robot_colour(&robot_ids, id)))
        }
        _ => None,
    };
    let fixtures = world.layout.fixtures.iter().zip(&blocks).zip(&placed).map(|((f, block), at)| {
        let (x, y) = (block.x, block.y);
        let selected = model.selection == Some(Selection::Fixture(f.name.clone()));
        let name = f.name.clone();
        let down = link.callback(move |e: MouseEvent| {
            e.stop_propagation();
            Msg::DragStart(name.clone())
        });
        let fill = if f.high { "#d9c7a5" } else { "#c7d9e8" };
        let open = scene.open.contains(&f.name);
        let font = (labels::FONT * at.scale).to_string();
        let line_y = |k: usize| (at.baseline + labels::LINE * at.scale * k as f64).to_string();
        let (tx, anchor) = (at.x.to_string(), at.anchor.svg());
        let objects = scene.objects_at.get(&f.name).cloned().unwrap_or_default();
        let n_objects = objects.len();
        let objects = objects.iter().enumerate().map(|(i, o)| {
            let sel = model.selection == Some(Selection::Object(o.name.clone()));
            let name = o.name.clone();
            let click = link.callback(move |e: MouseEvent| {
                e.stop_propagation();
                Msg::Select(Some(Selection::Object(name.clone())))
            });
            let dirty = o.flags.iter().any(|f| f == "dirty");
            let focused = focus.contains(&o.name);
            let class = classes!(
                "object", "label", dirty.then_some("dirty"), sel.then_some("selected"), focused.then_some("lesson-focus")
            );
            // An object's line starts at its own estimated left edge (for a left-anchored block,
            // the block's), glyph first: the glyph needs a known start, which text-anchor
            // `end` or `middle` would not give.
            let line = labels::Line::object(labels::object_line(o));
            let size = labels::FONT * at.scale;
            let left = labels::line_start(at.anchor, at.x, labels::text_width(&line, size));
            let baseline = at.baseline + labels::LINE * at.scale * (1 + i) as f64;
            let kind = class_of.get(o.name.as_str()).copied().unwrap_or("");
            html! { <>
                <g class="glyph" data-glyph={o.name.clone()} pointer-events="none">
                    { icons::object_icon(kind, &o.flags, left, baseline - 0.78 * size, 0.85 * size) }
                </g>
                <text x={(left + labels::ICON * size).to_string()} y={baseline.to_string()} text-anchor="start"
                    font-size={font.clone()} class={class} data-object={o.name.clone()} onmousedown={click}>{ line.text }</text>
            </> }
        });
        let robots = scene.robots_at.get(&f.name).cloned().unwrap_or_default();
        let robots = robots.iter().enumerate().map(|(k, r)| {
            let colour = robot_colour(&robot_ids, &r.id);
            let id = r.id.clone();
            let click = link.callback(move |e: MouseEvent| {
                e.stop_propagation();
                Msg::Select(Some(Selection::Robot(id.clone())))
            });
            let sel = model.selection == Some(Selection::Robot(r.id.clone()));
            html! {
                <g class={classes!("robot", sel.then_some("selected"))} data-robot={r.id.clone()} onmousedown={click}>
                    <text class="label" x={tx.clone()} y={line_y(1 + n_objects + k)} text-anchor={anchor} font-size={font.clone()} fill={colour}>
                        { format!("● {}", labels::robot_line(r)) }
                    </text>
                </g>
            }
        });
        let ring = labels::FIXTURE_HALF + labels::REACH_RING;
        let reached = reach.filter(|(r, _)| r.contains(&f.name)).map(|(_, colour)| html! {
            <rect class="reach" x={(x - ring).to_string()} y={(y - ring).to_string()}
                width={(2.0 * ring).to_string()} height={(2.0 * ring).to_string()} rx="0.1" fill="none" stroke={colour} stroke-width="0.05" />
        });
        html! {
            <g class={classes!("fixture", selected.then_some("selected"))} data-fixture={f.name.clone()}>
                <rect x={(x - labels::FIXTURE_HALF).to_string()} y={(y - labels::FIXTURE_HALF).to_string()} width="0.4" height="0.4" rx="0.06"
                    fill={fill} stroke={if selected { "#e07000" } else { "#555" }}
                    stroke-width={if selected { "0.07" } else { "0.02" }}
                    stroke-dasharray={if open { "0.08 0.04" } else { "none" }} onmousedown={down} />
                { for reached }
                <text class="label" x={tx.clone()} y={line_y(0)} text-anchor={anchor} font-size={font.clone()} font-weight="bold">
                    { &f.name }{ if open { " (open)" } else { "" } }
                </text>
                { for objects }
                { for robots }
            </g>
        }
    });
    let caption = caption(model);
    html! {
        <svg id={MAP_ID} tabindex="0" role="application" aria-label="map of the world: arrows move, Delete removes, n selects next"
            viewBox={format!("{} {} {} {}", vb.0, vb.1, vb.2, vb.3)}
            onmousemove={on_move} onmouseup={on_up.clone()} onmouseleave={on_up} ondblclick={on_dbl} onkeydown={on_key}>
            <rect x={vb.0.to_string()} y={vb.1.to_string()} width={vb.2.to_string()} height={vb.3.to_string()} fill="#f4f4f0"
                onclick={background.clone()} />
            { for rooms }
            { for doors }
            { for fixtures }
            <text x="0" y="-0.2" font-size="0.24" fill="#555" id="map-caption">{ caption }</text>
        </svg>
    }
}

/// What the map's colours and marks mean.
pub fn legend(model: &Model) -> Html {
    let robots = model.world.robot_ids().into_iter().enumerate().map(|(i, id)| {
        html! { <span class="key"><svg width="12" height="12" aria-hidden="true"><circle cx="6" cy="6" r="5" fill={ROBOT_COLOURS[i % 4]} /></svg>{ format!(" {id}") }</span> }
    });
    let mut kinds: Vec<&str> = model.world.objects.iter().map(|o| o.class.as_str()).collect();
    kinds.sort_unstable();
    kinds.dedup();
    let kinds = kinds.into_iter().map(|k| {
        html! { <span class="key" data-class={k.to_string()}>{ icons::legend_icon(k, &[], 14) }{ format!(" {k}") }</span> }
    });
    let state = |flag: &str, words: &'static str| {
        let kind = model.world.objects.first().map_or("", |o| o.class.as_str());
        html! { <span class="key">{ icons::legend_icon(kind, &[flag.to_string()], 14) }{ words }</span> }
    };
    let swatch = |fill: &'static str, dash: bool| {
        html! { <svg width="14" height="14" aria-hidden="true"><rect x="1" y="1" width="12" height="12" rx="2" fill={fill} stroke="#555"
        stroke-dasharray={if dash { "3 2" } else { "none" }} /></svg> }
    };
    html! {
        <p class="legend" id="legend" aria-label="map legend">
            <span class="key">{ swatch("#c7d9e8", false) }{ " fixture" }</span>
            <span class="key">{ swatch("#d9c7a5", false) }{ " high fixture (out of a short robot's reach)" }</span>
            <span class="key">{ swatch("#ffffff", true) }{ " open" }</span>
            { for kinds }
            { state("dirty", " dirty") }
            { state("cooked", " cooked") }
            { state("oats", " holding food") }
            { state("empty", " empty") }
            <span class="key"><span class="dirty">{ "name (dirty, …)" }</span>{ " an object's states in words (red: dirty)" }</span>
            <span class="key"><span class="focus">{ "name" }</span>{ " the lesson's highlight" }</span>
            <span class="key">{ "● robot, where it stands:" }</span>
            { for robots }
        </p>
    }
}

/// What the map shows, in words.
fn caption(model: &Model) -> String {
    let policy = model.view_policy;
    let Some(last) = model.steps.last() else {
        return "the world every task starts from".into();
    };
    let v = last.view(model.view_policy);
    if let Some(h) = model.hover {
        return format!(
            "step {}: the world after courteous candidate {} (not chosen unless marked)",
            v.record.step,
            h + 1
        );
    }
    let step = v.record.step;
    let free = v.interlude.as_ref().map_or("", |i| i.record.robot.as_str());
    match model.frame.and_then(|f| v.frames().get(f).map(|(what, _)| *what)) {
        Some(StepFrame::Start) => format!("{policy}, step {step}: before the plan"),
        Some(StepFrame::Plan(action)) => format!("{policy}, step {step}: after {action}"),
        Some(StepFrame::Between) => {
            format!("{policy}, after step {step}: before {free}, free, readies the world")
        }
        Some(StepFrame::Interlude(action)) => {
            format!("{policy}, after step {step}: {free}, free, did {action}")
        }
        None => format!("{policy}'s world after step {step}"),
    }
}
