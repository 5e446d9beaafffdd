//! A top-down picture of a world as SVG: rooms, doors, fixtures, and (given a state) where the
//! objects and robots are and what state the objects are in.

use crate::world::World;
use std::fmt::Write;

const SCALE: f64 = 85.0; // pixels per metre
const PAD: f64 = 20.0;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Renders `world` with the facts `facts` (e.g. from [`World::describe`]; the initial state's
/// when `None`).
pub fn render(world: &World, facts: Option<&[String]>) -> String {
    let init: Vec<String>;
    let facts = match facts {
        Some(f) => f,
        None => {
            init = world.init.iter().map(|f| f.to_string()).collect();
            &init
        }
    };
    let parsed: Vec<Vec<&str>> =
        facts.iter().map(|f| f.trim_matches(|c| c == '(' || c == ')').split_whitespace().collect()).collect();
    let maxx = world.layout.rooms.iter().map(|r| r.max.x).fold(0.0, f64::max);
    let maxy = world.layout.rooms.iter().map(|r| r.max.y).fold(0.0, f64::max);
    let (w, h) = (maxx * SCALE + 2.0 * PAD, maxy * SCALE + 2.0 * PAD + 30.0);
    let px = |m: f64| m * SCALE + PAD;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#fafafa"/>"##);
    for room in &world.layout.rooms {
        let _ = writeln!(
            s,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#ffffff" stroke="#333" stroke-width="4"/><text x="{:.1}" y="{:.1}" fill="#999" font-size="14">{}</text>"##,
            px(room.min.x),
            px(room.min.y),
            (room.max.x - room.min.x) * SCALE,
            (room.max.y - room.min.y) * SCALE,
            px(room.min.x) + 8.0,
            px(room.max.y) - 8.0,
            esc(&room.name)
        );
    }
    for d in &world.layout.doors {
        let _ = writeln!(
            s,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#ffffff" stroke-width="6"/>"##,
            px(d.a.x),
            px(d.a.y),
            px(d.b.x),
            px(d.b.y)
        );
    }
    for f in &world.layout.fixtures {
        let (x, y) = (px(f.pos.x), px(f.pos.y));
        // Labels go left of fixtures by a room's east wall, so they stay inside the room.
        let east = world.layout.rooms.get(f.room).is_some_and(|r| r.max.x - f.pos.x < 1.6);
        let (tx, anchor) = if east { (x - 14.0, "end") } else { (x + 14.0, "start") };
        let fill = if f.high { "#d9c7a5" } else { "#c7d9e8" };
        let _ = writeln!(
            s,
            r##"<rect x="{:.1}" y="{:.1}" width="22" height="22" rx="3" fill="{fill}" stroke="#555"/><text x="{tx:.1}" y="{:.1}" text-anchor="{anchor}" font-weight="bold">{}</text>"##,
            x - 11.0,
            y - 11.0,
            y - 2.0,
            esc(&f.name)
        );
        let mut line = 0.0;
        for p in parsed.iter().filter(|p| p.len() == 3 && p[0] == "at" && p[2] == f.name) {
            let item = p[1];
            let flags: Vec<&str> = parsed
                .iter()
                .filter(|q| {
                    q.len() >= 2 && q[1] == item && ["dirty", "empty", "cooked", "contains"].contains(&q[0])
                })
                .map(|q| if q[0] == "contains" { q[2] } else { q[0] })
                .collect();
            let label =
                if flags.is_empty() { item.to_string() } else { format!("{item} ({})", flags.join(", ")) };
            let colour = if flags.contains(&"dirty") { "#a33" } else { "#333" };
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" fill="{colour}">{}</text>"#,
                x + 14.0,
                y + 11.0 + line,
                esc(&label)
            );
            line += 12.0;
        }
        for (k, p) in
            parsed.iter().filter(|p| p.len() == 3 && p[0] == "robot-at" && p[2] == f.name).enumerate()
        {
            let held: Vec<&str> = parsed
                .iter()
                .filter(|q| q.len() == 3 && q[0] == "holding" && q[1] == p[1])
                .map(|q| q[2])
                .collect();
            let label =
                if held.is_empty() { p[1].to_string() } else { format!("{} [{}]", p[1], held.join(" ")) };
            let cy = y - 24.0 - 16.0 * k as f64;
            let _ = writeln!(
                s,
                r##"<circle cx="{x:.1}" cy="{cy:.1}" r="7" fill="#2a7"/><text x="{tx:.1}" y="{:.1}" text-anchor="{anchor}" fill="#175">{}</text>"##,
                cy + 4.0,
                esc(&label)
            );
        }
    }
    let _ = writeln!(
        s,
        r##"<text x="{PAD}" y="{:.1}" fill="#555">{} world, seed {} · blue: low fixture · tan: high · green: robot · red: dirty</text>"##,
        h - 10.0,
        world.kind.name(),
        world.seed
    );
    s.push_str("</svg>\n");
    s
}
