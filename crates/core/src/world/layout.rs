//! Floor plans: rooms, doors and fixtures, and the walking time between fixtures along the
//! shortest path around walls and through doors (never straight through a wall).

use crate::cost::tenths;
use serde::Serialize;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Grid resolution for path finding, in metres.
const CELL: f64 = 0.25;
/// Robot speed in metres per second.
pub const SPEED: f64 = 1.0;

/// A point in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Point {
    /// Metres east.
    pub x: f64,
    /// Metres south.
    pub y: f64,
}

/// An axis-aligned rectangular room.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Room {
    /// e.g. `kitchen`.
    pub name: String,
    /// Top-left corner.
    pub min: Point,
    /// Bottom-right corner.
    pub max: Point,
}

impl Room {
    /// Whether `p` lies strictly inside.
    pub fn contains(&self, p: Point) -> bool {
        p.x > self.min.x && p.x < self.max.x && p.y > self.min.y && p.y < self.max.y
    }
}

/// An opening in the wall two rooms share, given as a segment on that wall.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Door {
    /// One end.
    pub a: Point,
    /// The other end.
    pub b: Point,
}

/// Something robots walk to: a counter, a stove, a sofa, a table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fixture {
    /// Its PDDL name, e.g. `stove` or `table2`.
    pub name: String,
    /// What it is, e.g. `stove`, `dining-table`.
    pub class: String,
    /// Index of its room.
    pub room: usize,
    /// Where a robot stands to use it.
    pub pos: Point,
    /// Whether it is high (out of reach of short robots).
    pub high: bool,
}

/// A floor plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Layout {
    /// The rooms.
    pub rooms: Vec<Room>,
    /// Openings between rooms.
    pub doors: Vec<Door>,
    /// The fixtures.
    pub fixtures: Vec<Fixture>,
}

struct Grid {
    origin: Point,
    w: usize,
    h: usize,
    /// Room of each cell, if any.
    room: Vec<Option<usize>>,
}

impl Grid {
    fn new(layout: &Layout) -> Grid {
        let minx = layout.rooms.iter().map(|r| r.min.x).fold(f64::INFINITY, f64::min);
        let miny = layout.rooms.iter().map(|r| r.min.y).fold(f64::INFINITY, f64::min);
        let maxx = layout.rooms.iter().map(|r| r.max.x).fold(f64::NEG_INFINITY, f64::max);
        let maxy = layout.rooms.iter().map(|r| r.max.y).fold(f64::NEG_INFINITY, f64::max);
        let w = ((maxx - minx) / CELL).ceil() as usize;
        let h = ((maxy - miny) / CELL).ceil() as usize;
        let origin = Point { x: minx, y: miny };
        let mut room = vec![None; w * h];
        for j in 0..h {
            for i in 0..w {
                let c = Point { x: minx + (i as f64 + 0.5) * CELL, y: miny + (j as f64 + 0.5) * CELL };
                room[j * w + i] = layout.rooms.iter().position(|r| r.contains(c));
            }
        }
        Grid { origin, w, h, room }
    }

    fn cell_of(&self, p: Point) -> usize {
        let i = (((p.x - self.origin.x) / CELL) as usize).min(self.w - 1);
        let j = (((p.y - self.origin.y) / CELL) as usize).min(self.h - 1);
        j * self.w + i
    }

    fn centre(&self, c: usize) -> Point {
        Point {
            x: self.origin.x + ((c % self.w) as f64 + 0.5) * CELL,
            y: self.origin.y + ((c / self.w) as f64 + 0.5) * CELL,
        }
    }
}

/// Whether the step between neighbouring cell centres `a` and `b` crosses a door (rather than a
/// wall). Walls need not lie on cell boundaries.
fn through_door(doors: &[Door], a: Point, b: Point) -> bool {
    doors.iter().any(|d| {
        if (d.a.x - d.b.x).abs() < 1e-9 {
            let (y0, y1) = (d.a.y.min(d.b.y), d.a.y.max(d.b.y));
            a.x.min(b.x) < d.a.x && d.a.x < a.x.max(b.x) && (y0..=y1).contains(&a.y)
        } else {
            let (x0, x1) = (d.a.x.min(d.b.x), d.a.x.max(d.b.x));
            a.y.min(b.y) < d.a.y && d.a.y < a.y.max(b.y) && (x0..=x1).contains(&a.x)
        }
    })
}

impl Layout {
    /// Walking distance in metres between every pair of fixtures (Dijkstra on a 25 cm grid,
    /// 8-connected inside a room, through doors between rooms). `None` where no path exists.
    pub fn path_lengths(&self) -> Vec<Vec<Option<f64>>> {
        let g = Grid::new(self);
        let starts: Vec<usize> = self.fixtures.iter().map(|f| g.cell_of(f.pos)).collect();
        starts
            .iter()
            .map(|&s| {
                let d = self.dijkstra(&g, s);
                starts.iter().map(|&t| d[t].is_finite().then_some(d[t])).collect()
            })
            .collect()
    }

    fn dijkstra(&self, g: &Grid, start: usize) -> Vec<f64> {
        let mut dist = vec![f64::INFINITY; g.w * g.h];
        let mut heap = BinaryHeap::new();
        dist[start] = 0.0;
        // Distances in micrometres as integers, so the heap has a total order.
        heap.push(Reverse((0u64, start)));
        while let Some(Reverse((d, c))) = heap.pop() {
            let d = d as f64 / 1e6;
            if d > dist[c] + 1e-9 {
                continue;
            }
            let (ci, cj) = ((c % g.w) as i64, (c / g.w) as i64);
            for (di, dj) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)] {
                let (ni, nj) = (ci + di, cj + dj);
                if ni < 0 || nj < 0 || ni >= g.w as i64 || nj >= g.h as i64 {
                    continue;
                }
                let n = nj as usize * g.w + ni as usize;
                let (Some(ra), Some(rb)) = (g.room[c], g.room[n]) else { continue };
                let diagonal = di != 0 && dj != 0;
                let ok = if ra == rb {
                    // No cutting corners: both orthogonal neighbours must be in the room too.
                    !diagonal
                        || (g.room[cj as usize * g.w + ni as usize] == Some(ra)
                            && g.room[nj as usize * g.w + ci as usize] == Some(ra))
                } else {
                    !diagonal && through_door(&self.doors, g.centre(c), g.centre(n))
                };
                if !ok {
                    continue;
                }
                let step = if diagonal { CELL * std::f64::consts::SQRT_2 } else { CELL };
                let nd = dist[c] + step;
                if nd + 1e-9 < dist[n] {
                    dist[n] = nd;
                    heap.push(Reverse(((nd * 1e6) as u64, n)));
                }
            }
        }
        dist
    }

    /// Travel time between every pair of fixtures in tenths of a second (at [`SPEED`]); `None`
    /// where a fixture cannot be reached.
    pub fn travel_tenths(&self) -> Vec<Vec<Option<u64>>> {
        self.path_lengths()
            .into_iter()
            .map(|row| row.into_iter().map(|d| d.map(|m| tenths(m / SPEED).ceil().max(1.0) as u64)).collect())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_rooms(door_y: f64) -> Layout {
        let room = |name: &str, x0: f64, x1: f64| Room {
            name: name.into(),
            min: Point { x: x0, y: 0.0 },
            max: Point { x: x1, y: 4.0 },
        };
        let fixture = |name: &str, room: usize, x: f64, y: f64| Fixture {
            name: name.into(),
            class: name.into(),
            room,
            pos: Point { x, y },
            high: false,
        };
        Layout {
            rooms: vec![room("a", 0.0, 4.0), room("b", 4.0, 8.0)],
            doors: vec![Door { a: Point { x: 4.0, y: door_y }, b: Point { x: 4.0, y: door_y + 1.0 } }],
            fixtures: vec![fixture("p", 0, 3.5, 0.5), fixture("q", 1, 4.5, 0.5)],
        }
    }

    #[test]
    fn a_wall_off_the_grid_still_has_its_door() {
        let mut l = two_rooms(1.0);
        l.rooms[0].max.x = 3.7;
        l.rooms[1].min.x = 3.7;
        l.doors[0].a.x = 3.7;
        l.doors[0].b.x = 3.7;
        assert!(l.path_lengths()[0][1].is_some());
    }

    #[test]
    fn paths_go_through_the_door_not_the_wall() {
        // 1 m apart through the wall; with the door 3 m south, the walk is much longer.
        let near = two_rooms(0.0).path_lengths()[0][1].unwrap();
        let far = two_rooms(3.0).path_lengths()[0][1].unwrap();
        assert!(near < 1.5, "{near}");
        assert!(far > 5.0, "{far}");
        let d = two_rooms(3.0).path_lengths();
        assert_eq!(d[0][0], Some(0.0));
        assert!((d[0][1].unwrap() - d[1][0].unwrap()).abs() < 1e-9, "symmetric");
    }
}
