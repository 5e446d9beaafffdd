//! Where the map writes each fixture's label block (its name, the objects on it, the robots at
//! it): beside, above or below the fixture, inside its room, clear of every other block, every
//! fixture and every room's name. Greedy, largest block first: each takes the first of a fixed
//! list of spots that fits, at full size, then smaller; a block that fits nowhere takes the spot
//! that overlaps least, unless moving the one block in its way makes room. Text widths are
//! estimated from character counts (generously), an object's line with room for its glyph;
//! the end-to-end test checks the real boxes in Chromium. Pure data in and out, tested natively.

use crate::scene::{Scene, ShownObject, ShownRobot};
use courtesy_core::world::layout::Point;
use courtesy_core::World;

/// An axis-aligned box in metres (`y` grows downwards, as on the map).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left.
    pub x0: f64,
    /// Top.
    pub y0: f64,
    /// Right.
    pub x1: f64,
    /// Bottom.
    pub y1: f64,
}

impl Rect {
    fn overlap(&self, o: &Rect) -> f64 {
        let w = (self.x1.min(o.x1) - self.x0.max(o.x0)).max(0.0);
        let h = (self.y1.min(o.y1) - self.y0.max(o.y0)).max(0.0);
        w * h
    }

    fn inside(&self, o: &Rect) -> bool {
        self.x0 >= o.x0 && self.x1 <= o.x1 && self.y0 >= o.y0 && self.y1 <= o.y1
    }

    fn area(&self) -> f64 {
        (self.x1 - self.x0) * (self.y1 - self.y0)
    }

    fn grown(&self, by: f64) -> Rect {
        Rect { x0: self.x0 - by, y0: self.y0 - by, x1: self.x1 + by, y1: self.y1 + by }
    }
}

/// One line of a label block.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Its text.
    pub text: String,
    /// Bold (the fixture's name).
    pub bold: bool,
    /// Led by an object's glyph ([`ICON`] ems wide).
    pub icon: bool,
}

impl Line {
    /// A plain line.
    pub fn plain(text: impl Into<String>) -> Line {
        Line { text: text.into(), bold: false, icon: false }
    }

    /// An object's line, led by its glyph.
    pub fn object(text: impl Into<String>) -> Line {
        Line { text: text.into(), bold: false, icon: true }
    }
}

/// A fixture's label block to place.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// The fixture's centre.
    pub x: f64,
    /// The fixture's centre.
    pub y: f64,
    /// The room it must stay in.
    pub room: Rect,
    /// Its lines, top to bottom.
    pub lines: Vec<Line>,
}

/// How a text is anchored at its `x`, as SVG's `text-anchor`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// `x` is where the text starts.
    Start,
    /// `x` is its middle.
    Middle,
    /// `x` is where it ends.
    End,
}

impl Anchor {
    /// The SVG attribute value.
    pub fn svg(self) -> &'static str {
        match self {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        }
    }
}

/// Where a block goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The lines' `x`.
    pub x: f64,
    /// How they hang from it.
    pub anchor: Anchor,
    /// The first line's baseline; each next one is [`LINE`] × `scale` lower.
    pub baseline: f64,
    /// Text size relative to [`FONT`].
    pub scale: f64,
    /// The block's estimated box.
    pub rect: Rect,
}

/// The width an object's glyph and the space after it take, in ems of its line's font.
pub const ICON: f64 = 1.1;
/// Text size of a label line at scale 1, metres.
pub const FONT: f64 = 0.18;
/// Line spacing at scale 1, metres.
pub const LINE: f64 = 0.22;
/// Half the side of a fixture's square, metres.
pub const FIXTURE_HALF: f64 = 0.2;
/// How far a selected robot's reach outline stands off a fixture's square, metres.
pub const REACH_RING: f64 = 0.07;
/// Clear space kept around every block, metres.
const GAP: f64 = 0.05;
/// The walls' half-thickness plus a margin, kept clear inside each room, metres.
const WALL: f64 = 0.1;
/// Sizes tried in turn before a block is squeezed in where it overlaps least.
const SCALES: [f64; 3] = [1.0, 0.85, 0.7];

/// A generous estimate of a line's width at `font` metres (the page's sans-serif runs about
/// 0.55 em a character, bold 0.6).
pub fn text_width(line: &Line, font: f64) -> f64 {
    let per = if line.bold { 0.64 } else { 0.6 };
    line.text.chars().count() as f64 * font * per + if line.icon { ICON * font } else { 0.0 }
}

fn size(block: &Block, scale: f64) -> (f64, f64) {
    let w = block.lines.iter().map(|l| text_width(l, FONT * scale)).fold(0.0, f64::max);
    let h = LINE * scale * block.lines.len() as f64 + 0.04 * scale;
    (w, h)
}

/// The spots tried for a block `h` tall around a fixture at (`x`, `y`), best first: to its
/// right or left, level with it, then higher or lower; below or above it.
fn spots(x: f64, y: f64, h: f64) -> Vec<(Anchor, f64, f64)> {
    let side = FIXTURE_HALF + 0.08;
    // The block's top such that its first line (the fixture's name) reads level with the fixture.
    let level = y - 0.14;
    let mut out = Vec::new();
    // Level, then with its bottom level with the fixture's (a tall block by a south wall), then
    // ever further up and down.
    let mut dys = vec![0.0, -(h - 0.3)];
    dys.extend((1..=10).flat_map(|k| [-0.2 * k as f64, 0.2 * k as f64]));
    for away in [side, side + 0.4] {
        for &dy in &dys {
            out.push((Anchor::Start, x + away, level + dy));
            out.push((Anchor::End, x - away, level + dy));
        }
    }
    for dx in [0.0, 0.4, -0.4, 0.8, -0.8, 1.2, -1.2] {
        out.push((Anchor::Middle, x + dx, y + side));
        out.push((Anchor::Middle, x + dx, y - side - h));
    }
    out
}

/// Where a line `w` wide that hangs from `x` by `anchor` starts.
pub fn line_start(anchor: Anchor, x: f64, w: f64) -> f64 {
    match anchor {
        Anchor::Start => x,
        Anchor::Middle => x - w / 2.0,
        Anchor::End => x - w,
    }
}

fn rect_of(anchor: Anchor, x: f64, top: f64, w: f64, h: f64) -> Rect {
    let x0 = line_start(anchor, x, w);
    Rect { x0, y0: top, x1: x0 + w, y1: top + h }
}

/// Places every block (in their order in the answer) clear of `obstacles` and of each other.
/// Largest first; a block that found no clear spot is mended if moving one block in its way
/// clears a spot for it, else goes first in the next round, up to a few rounds, and the round
/// with the fewest such blocks is kept.
pub fn place(blocks: &[Block], obstacles: &[Rect]) -> Vec<Placement> {
    let mut order: Vec<usize> = (0..blocks.len()).collect();
    order.sort_by(|&a, &b| {
        let (wa, ha) = size(&blocks[a], 1.0);
        let (wb, hb) = size(&blocks[b], 1.0);
        (wb * hb).total_cmp(&(wa * ha)).then(a.cmp(&b))
    });
    let mut best: Option<(usize, Vec<Placement>)> = None;
    for _round in 0..4 {
        let (mut placed, failed) = place_in(blocks, obstacles, &order);
        let failed = repair(blocks, obstacles, &mut placed, failed);
        let better = best.as_ref().is_none_or(|(n, _)| failed.len() < *n);
        let done = failed.is_empty();
        if better {
            best = Some((failed.len(), placed));
        }
        if done {
            break;
        }
        order.retain(|i| !failed.contains(i));
        order.splice(0..0, failed);
    }
    best.map(|(_, p)| p).unwrap_or_default()
}

/// One greedy round in `order`: the placements, and the blocks that found no clear spot.
fn place_in(blocks: &[Block], obstacles: &[Rect], order: &[usize]) -> (Vec<Placement>, Vec<usize>) {
    let mut taken: Vec<Rect> = obstacles.to_vec();
    taken.extend(blocks.iter().map(|b| fixture_rect(b.x, b.y)));
    let mut out = vec![None; blocks.len()];
    let mut failed = Vec::new();
    for &i in order {
        let b = &blocks[i];
        let room =
            Rect { x0: b.room.x0 + WALL, y0: b.room.y0 + WALL, x1: b.room.x1 - WALL, y1: b.room.y1 - WALL };
        let mut best: Option<(f64, Placement)> = None;
        'sizes: for scale in SCALES {
            let (w, h) = size(b, scale);
            for (anchor, x, top) in spots(b.x, b.y, h) {
                let rect = rect_of(anchor, x, top, w, h);
                let outside = rect.area() - rect.overlap(&room);
                let overlap: f64 = taken.iter().map(|t| t.overlap(&rect.grown(GAP))).sum();
                let placement = Placement { x, anchor, baseline: top + 0.8 * FONT * scale, scale, rect };
                if outside <= 1e-9 && overlap <= 1e-9 && rect.inside(&room) {
                    best = Some((0.0, placement));
                    break 'sizes;
                }
                let badness = overlap + 10.0 * outside;
                if scale == SCALES[SCALES.len() - 1] && best.is_none_or(|(b, _)| badness < b) {
                    best = Some((badness, placement));
                }
            }
        }
        let (badness, p) = best.expect("every block has spots");
        if badness > 0.0 {
            failed.push(i);
        }
        taken.push(p.rect);
        out[i] = Some(p);
    }
    (out.into_iter().map(|p| p.expect("every block is placed")).collect(), failed)
}

/// Every placement of `b` tried, largest size first.
fn candidates(b: &Block) -> impl Iterator<Item = Placement> + '_ {
    SCALES.iter().flat_map(move |&scale| {
        let (w, h) = size(b, scale);
        spots(b.x, b.y, h).into_iter().map(move |(anchor, x, top)| Placement {
            x,
            anchor,
            baseline: top + 0.8 * FONT * scale,
            scale,
            rect: rect_of(anchor, x, top, w, h),
        })
    })
}

/// The part of `room` a block may take: clear of its walls.
fn inner(room: &Rect) -> Rect {
    Rect { x0: room.x0 + WALL, y0: room.y0 + WALL, x1: room.x1 - WALL, y1: room.y1 - WALL }
}

/// Whether `r` lies in `room` and keeps [`GAP`] from everything `taken`.
fn clear(r: &Rect, room: &Rect, taken: &[Rect]) -> bool {
    r.inside(room) && taken.iter().all(|t| t.overlap(&r.grown(GAP)) <= 1e-9)
}

/// Mends each block of `failed`: it takes a spot of its that is now clear, or one that a single
/// other block stands in the way of, that block moving to another clear spot. Returns those of
/// `failed` (and of the blocks moved) still not clear. (Two crowded fixtures side by side by a
/// wall: the greedy pass gives the first the spot both want.)
fn repair(blocks: &[Block], obstacles: &[Rect], placed: &mut [Placement], failed: Vec<usize>) -> Vec<usize> {
    let mut fixed: Vec<Rect> = obstacles.to_vec();
    fixed.extend(blocks.iter().map(|b| fixture_rect(b.x, b.y)));
    let all_but = |placed: &[Placement], skip: &[usize]| -> Vec<Rect> {
        let mut taken = fixed.clone();
        taken.extend((0..placed.len()).filter(|k| !skip.contains(k)).map(|k| placed[k].rect));
        taken
    };
    let is_clear = |placed: &[Placement], i: usize| {
        clear(&placed[i].rect, &inner(&blocks[i].room), &all_but(placed, &[i]))
    };
    let mut touched = failed.clone();
    'failed: for f in failed {
        if is_clear(placed, f) {
            continue;
        }
        let room_f = inner(&blocks[f].room);
        let spots: Vec<Placement> =
            candidates(&blocks[f]).filter(|c| clear(&c.rect, &room_f, &fixed)).collect();
        // Each blocker's spots clear of all but `f` and itself, found once.
        let mut free: Vec<Option<Vec<Placement>>> = vec![None; placed.len()];
        for spot in spots {
            let mut blockers =
                (0..placed.len()).filter(|&j| j != f && placed[j].rect.overlap(&spot.rect.grown(GAP)) > 1e-9);
            match (blockers.next(), blockers.next()) {
                (None, _) => {
                    placed[f] = spot;
                    continue 'failed;
                }
                (Some(j), None) => {
                    let room_j = inner(&blocks[j].room);
                    let taken = all_but(placed, &[f, j]);
                    let spots_j = free[j].get_or_insert_with(|| {
                        candidates(&blocks[j]).filter(|c| clear(&c.rect, &room_j, &taken)).collect()
                    });
                    if let Some(moved) = spots_j.iter().find(|c| clear(&c.rect, &room_j, &[spot.rect])) {
                        placed[f] = spot;
                        placed[j] = *moved;
                        touched.push(j);
                        continue 'failed;
                    }
                }
                _ => {}
            }
        }
    }
    touched.sort_unstable();
    touched.dedup();
    touched.into_iter().filter(|&i| !is_clear(placed, i)).collect()
}

/// A fixture's square (blocks keep [`GAP`] from it, as from everything).
pub fn fixture_rect(x: f64, y: f64) -> Rect {
    Rect { x0: x - FIXTURE_HALF, y0: y - FIXTURE_HALF, x1: x + FIXTURE_HALF, y1: y + FIXTURE_HALF }
}

/// The estimated box of a room's name written at (`x`, `baseline`) in `font` metres.
pub fn text_rect(text: &str, x: f64, baseline: f64, font: f64) -> Rect {
    let w = text_width(&Line::plain(text), font);
    Rect { x0: x, y0: baseline - 0.8 * font, x1: x + w, y1: baseline + 0.25 * font }
}

/// How the map writes an object: its name and its states.
pub fn object_line(o: &ShownObject) -> String {
    if o.flags.is_empty() {
        o.name.clone()
    } else {
        format!("{} ({})", o.name, o.flags.join(", "))
    }
}

/// How the map writes a robot: its id and what it holds.
pub fn robot_line(r: &ShownRobot) -> String {
    if r.holding.is_empty() {
        r.id.clone()
    } else {
        format!("{} [{}]", r.id, r.holding.join(" "))
    }
}

/// The label blocks the map draws for `scene` in `world` (one per fixture, in the layout's
/// order; a fixture being dragged is at `dragged`), and the rooms' names, which blocks avoid.
pub fn blocks(world: &World, scene: &Scene, dragged: Option<(&str, Point)>) -> (Vec<Block>, Vec<Rect>) {
    let rooms: Vec<Rect> = world
        .layout
        .rooms
        .iter()
        .map(|r| Rect { x0: r.min.x, y0: r.min.y, x1: r.max.x, y1: r.max.y })
        .collect();
    let blocks = world
        .layout
        .fixtures
        .iter()
        .map(|f| {
            let pos = match dragged {
                Some((name, p)) if name == f.name => p,
                _ => f.pos,
            };
            let open = if scene.open.contains(&f.name) { " (open)" } else { "" };
            let mut lines = vec![Line { text: format!("{}{open}", f.name), bold: true, icon: false }];
            let objects = scene.objects_at.get(&f.name).into_iter().flatten();
            lines.extend(objects.map(|o| Line::object(object_line(o))));
            let robots = scene.robots_at.get(&f.name).into_iter().flatten();
            lines.extend(robots.map(|r| Line::plain(format!("● {}", robot_line(r)))));
            let room = rooms.get(f.room).copied().unwrap_or(Rect { x0: -1e3, y0: -1e3, x1: 1e3, y1: 1e3 });
            Block { x: pos.x, y: pos.y, room, lines }
        })
        .collect();
    (blocks, world.layout.rooms.iter().map(|r| room_name_rect(&r.name, r.min.x, r.max.y)).collect())
}

/// Room names' size, metres.
pub const ROOM_FONT: f64 = 0.3;

/// Where a room's name is written (bottom left inside it): `x` and baseline.
pub fn room_name_at(min_x: f64, max_y: f64) -> (f64, f64) {
    (min_x + 0.15, max_y - 0.15)
}

fn room_name_rect(name: &str, min_x: f64, max_y: f64) -> Rect {
    let (x, baseline) = room_name_at(min_x, max_y);
    text_rect(name, x, baseline, ROOM_FONT)
}

#[cfg(test)]
mod tests {
    use super::*;
    use courtesy_core::{World, WorldKind};

    fn blocks_of(world: &World) -> (Vec<Block>, Vec<Rect>) {
        let mut facts: Vec<String> = world.init.iter().map(|f| f.to_string()).collect();
        facts.extend(world.robot_ids().iter().map(|r| format!("(present {r})")));
        blocks(world, &Scene::of(&facts), None)
    }

    #[test]
    fn blocks_stay_in_their_rooms_clear_of_each_other_on_generated_worlds() {
        let (mut clear, mut all, mut crowded) = (0, 0, Vec::new());
        for kind in [WorldKind::Restaurant, WorldKind::Home] {
            for seed in 0..20 {
                let world = World::generate(kind, seed);
                let (blocks, obstacles) = blocks_of(&world);
                let placed = place(&blocks, &obstacles);
                all += 1;
                let inside = placed.iter().zip(&blocks).all(|(p, b)| p.rect.inside(&b.room));
                let apart = placed.iter().enumerate().all(|(i, p)| {
                    placed[i + 1..].iter().all(|q| p.rect.overlap(&q.rect) < 1e-9)
                        && blocks.iter().all(|b| p.rect.overlap(&fixture_rect(b.x, b.y)) < 1e-9)
                        && obstacles.iter().all(|o| p.rect.overlap(o) < 1e-9)
                });
                clear += usize::from(inside && apart);
                if !(inside && apart) {
                    crowded.push(format!("{kind:?} {seed}"));
                }
            }
        }
        assert_eq!(clear, all, "labels overlap or leave their room in {crowded:?}");
    }

    #[test]
    fn a_crowded_fixture_shrinks_its_block_and_a_hopeless_one_overlaps_least() {
        let room = Rect { x0: 0.0, y0: 0.0, x1: 3.0, y1: 3.0 };
        let line = |t: &str| Line::object(t);
        let block = |n: usize| Block {
            x: 1.5,
            y: 1.5,
            room,
            lines: (0..n).map(|i| line(&format!("item-{i}"))).collect(),
        };
        let p = place(&[block(3)], &[]);
        assert_eq!(p[0].scale, 1.0);
        assert!(p[0].rect.inside(&room));
        // Fourteen lines (3.1 m) do not fit in a 3 m room at full size.
        let p = place(&[block(14)], &[]);
        assert!(p[0].scale < 1.0, "{p:?}");
        let hopeless = block(40);
        let p = place(std::slice::from_ref(&hopeless), &[]);
        assert_eq!(p[0].scale, SCALES[SCALES.len() - 1], "the smallest size");
        // ...at the spot that overlaps least: its own fixture, and (ten times) outside the room.
        let inner = Rect { x0: room.x0 + WALL, y0: room.y0 + WALL, x1: room.x1 - WALL, y1: room.y1 - WALL };
        let badness = |r: &Rect| {
            fixture_rect(hopeless.x, hopeless.y).overlap(&r.grown(GAP))
                + 10.0 * (r.area() - r.overlap(&inner))
        };
        let (w, h) = size(&hopeless, p[0].scale);
        let least = spots(hopeless.x, hopeless.y, h)
            .into_iter()
            .map(|(a, x, top)| badness(&rect_of(a, x, top, w, h)))
            .fold(f64::INFINITY, f64::min);
        assert!(
            (badness(&p[0].rect) - least).abs() < 1e-9,
            "{} against the least {least}",
            badness(&p[0].rect)
        );
    }
}
