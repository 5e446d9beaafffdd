//! Helpers the world generators share: seeded draws and places along walls.

use crate::world::layout::{Point, Room};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The generator for `seed`; every world and sequence draws from one of these, never a global.
pub fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    use rand::SeedableRng;
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

/// A uniform draw in `[lo, hi]`, rounded to 10 cm so layouts print cleanly.
pub fn metres(r: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    (r.random_range(lo..=hi) * 10.0).round() / 10.0
}

/// Points 0.5 m inside the walls of `room`, `spacing` apart, clear of corners and of `avoid`.
pub fn wall_slots(room: &Room, spacing: f64, avoid: &[Point]) -> Vec<Point> {
    let inset = 0.5;
    let mut out = Vec::new();
    let (x0, y0, x1, y1) = (room.min.x + inset, room.min.y + inset, room.max.x - inset, room.max.y - inset);
    let mut along = |from: f64, to: f64, f: &dyn Fn(f64) -> Point| {
        let mut t = from + 0.4;
        while t <= to - 0.4 + 1e-9 {
            out.push(f(t));
            t += spacing;
        }
    };
    along(x0, x1, &|x| Point { x, y: y0 });
    along(x0, x1, &|x| Point { x, y: y1 });
    along(y0, y1, &|y| Point { x: x0, y });
    along(y0, y1, &|y| Point { x: x1, y });
    out.retain(|p| avoid.iter().all(|a| (p.x - a.x).hypot(p.y - a.y) > 1.0));
    out
}

/// Points inside `room` on a `spacing` grid, at least 1.2 m from the walls.
pub fn interior_points(room: &Room, spacing: f64) -> Vec<Point> {
    let mut out = Vec::new();
    let mut y = room.min.y + 1.2;
    while y <= room.max.y - 1.2 + 1e-9 {
        let mut x = room.min.x + 1.2;
        while x <= room.max.x - 1.2 + 1e-9 {
            out.push(Point { x, y });
            x += spacing;
        }
        y += spacing;
    }
    out
}

/// Removes and returns a random element.
pub fn take<T>(r: &mut ChaCha8Rng, v: &mut Vec<T>) -> T {
    let i = r.random_range(0..v.len());
    v.swap_remove(i)
}

/// A random element.
pub fn pick<'a, T>(r: &mut ChaCha8Rng, v: &'a [T]) -> &'a T {
    &v[r.random_range(0..v.len())]
}
