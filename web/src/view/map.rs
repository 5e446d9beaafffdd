//! The top-down map: rooms, doors, fixtures, objects with their states, robots. Drag a fixture
//! to move it, double-click the floor to add one, click to select; with the map focused, the
//! keyboard does the same (see the editor's hints).

use crate::app::App;
use crate::model::{Model, Msg, Selection};
use crate::scene::Scene;
use courtesy_core::world::layout::Point;
use yew::html::Scope;
use yew::prelude::*;

/// The map's `id`, by which pointer positions are turned into metres.
pub const MAP_ID: &str = "map";

/// Robots' colours, in the world's robot order.
pub const ROBOT_COLOURS: [&str; 4] = ["#1b7f4c", "#7b3fb5", "#c2571a", "#1f5fa8"];

/// The map's view box in metres, `(x, y, width, height)`: the rooms, and below them room for
/// the longest list of objects on a fixture by the south wall.
fn view_box(model: &Model, scene: &Scene) -> (f64, f64, f64, f64) {
    let rooms = &model.world.layout.rooms;
    let maxx = rooms.iter().map(|r| r.max.x).fold(0.0, f64::max);
    let listed = model.world.layout.fixtures.iter().map(|f| {
        let n = scene.objects_at.get(&f.name).map_or(0, Vec::len);
        f.pos.y + 0.3 + 0.22 * n as f64
    });
    let maxy = rooms.iter().map(|r| r.max.y).chain(listed).fold(0.0, f64::max);
    (-0.4, -0.6, maxx + 0.8, maxy + 1.0)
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

fn label(o: &crate::scene::ShownObject) -> String {
    if o.flags.is_empty() {
        o.name.clone()
    } else {
        format!("{} ({})", o.name, o.flags.join(", "))
    }
}

/// The map, showing [`Model::shown_facts`].
pub fn map(model: &Model, link: &Scope<App>) -> Html {
    let facts = model.shown_facts();
    let scene = Scene::of(&facts);
    let vb = view_box(model, &scene);
    let world = &model.world;
    let on_move = link.batch_callback(move |e: MouseEvent| metres(&e, vb).map(|(x, y)| Msg::DragMove(x, y)));
    let dragging = model.drag.is_some();
    let on_up = link.batch_callback(move |_: MouseEvent| dragging.then_some(Msg::DragEnd));
    let on_dbl =
        link.batch_callback(move |e: MouseEvent| metres(&e, vb).map(|(x, y)| Msg::AddFixtureAt(x, y)));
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
                <text x={(room.min.x + 0.15).to_string()} y={(room.max.y - 0.15).to_string()}
                    class="room-name" font-size="0.3" fill="#999">{ &room.name }</text>
            </g>
        }
    }).collect();
    let doors = world.layout.doors.iter().map(|d| {
        html! { <line x1={d.a.x.to_string()} y1={d.a.y.to_string()} x2={d.b.x.to_string()} y2={d.b.y.to_string()}
            stroke="#ffffff" stroke-width="0.12" /> }
    });
    let robot_ids = world.robot_ids();
    let fixtures = world.layout.fixtures.iter().map(|f| {
        let pos = match &model.drag {
            Some((name, p)) if name == &f.name => *p,
            _ => f.pos,
        };
        let Point { x, y } = pos;
        let selected = model.selection == Some(Selection::Fixture(f.name.clone()));
        let name = f.name.clone();
        let down = link.callback(move |e: MouseEvent| {
            e.stop_propagation();
            Msg::DragStart(name.clone())
        });
        let east = world.layout.rooms.get(f.room).is_some_and(|r| r.max.x - x < 1.8);
        let (tx, anchor) = if east { (x - 0.3, "end") } else { (x + 0.3, "start") };
        let fill = if f.high { "#d9c7a5" } else { "#c7d9e8" };
        let open = scene.open.contains(&f.name);
        let objects = scene.objects_at.get(&f.name).cloned().unwrap_or_default();
        let objects = objects.iter().enumerate().map(|(i, o)| {
            let sel = model.selection == Some(Selection::Object(o.name.clone()));
            let name = o.name.clone();
            let click = link.callback(move |e: MouseEvent| {
                e.stop_propagation();
                Msg::Select(Some(Selection::Object(name.clone())))
            });
            let dirty = o.flags.iter().any(|f| f == "dirty");
            let class = classes!("object", dirty.then_some("dirty"), sel.then_some("selected"));
            html! {
                <text x={tx.to_string()} y={(y + 0.3 + 0.22 * i as f64).to_string()} text-anchor={anchor}
                    font-size="0.18" class={class} data-object={o.name.clone()} onmousedown={click}>{ label(o) }</text>
            }
        });
        let robots = scene.robots_at.get(&f.name).cloned().unwrap_or_default();
        let robots = robots.iter().enumerate().map(|(k, r)| {
            let colour = robot_ids.iter().position(|id| id == &r.id).map_or("#444", |i| ROBOT_COLOURS[i % 4]);
            let cy = y - 0.45 - 0.32 * k as f64;
            let id = r.id.clone();
            let click = link.callback(move |e: MouseEvent| {
                e.stop_propagation();
                Msg::Select(Some(Selection::Robot(id.clone())))
            });
            let held = if r.holding.is_empty() { String::new() } else { format!(" [{}]", r.holding.join(" ")) };
            let sel = model.selection == Some(Selection::Robot(r.id.clone()));
            html! {
                <g class={classes!("robot", sel.then_some("selected"))} data-robot={r.id.clone()} onmousedown={click}>
                    <circle cx={x.to_string()} cy={cy.to_string()} r="0.14" fill={colour} />
                    <text x={tx.to_string()} y={(cy + 0.07).to_string()} text-anchor={anchor} font-size="0.18" fill={colour}>
                        { format!("{}{held}", r.id) }
                    </text>
                </g>
            }
        });
        html! {
            <g class={classes!("fixture", selected.then_some("selected"))} data-fixture={f.name.clone()}>
                <rect x={(x - 0.2).to_string()} y={(y - 0.2).to_string()} width="0.4" height="0.4" rx="0.06"
                    fill={fill} stroke={if selected { "#e07000" } else { "#555" }}
                    stroke-width={if selected { "0.07" } else { "0.02" }}
                    stroke-dasharray={if open { "0.08 0.04" } else { "none" }} onmousedown={down} />
                <text x={tx.to_string()} y={(y + 0.06).to_string()} text-anchor={anchor} font-size="0.2" font-weight="bold">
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
    match model.frame {
        Some(0) => format!("{policy}, step {}: before the plan", v.record.step),
        Some(f) => format!(
            "{policy}, step {}: after {}",
            v.record.step,
            v.record.plan.get(f - 1).map_or("", String::as_str)
        ),
        None => format!("{policy}'s world after step {}", v.record.step),
    }
}
