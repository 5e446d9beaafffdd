//! Fuzzes the edit machinery the web app's kitchen builder uses: a generated world, then a
//! sequence of edits chosen by the input from the world's own names, classes and states (so
//! most are meaningful, unlike random text). Every edit is made or refused with an error, never
//! a panic, and the world after the accepted edits must still export, for every task of every
//! robot, a PDDL problem that the PDDL front end reads.
#![no_main]

use courtesy_core::world::edit::{addable_fixtures, addable_objects, apply, states_of, Edit};
use courtesy_core::world::{World, WorldKind};
use courtesy_pddl::{parse_problem, Source};
use libfuzzer_sys::fuzz_target;

struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn byte(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }
    fn pick<'s, T>(&mut self, items: &'s [T]) -> Option<&'s T> {
        if items.is_empty() {
            return None;
        }
        items.get(self.byte()? as usize % items.len())
    }
    /// A coordinate in metres, mostly inside the world, sometimes far outside.
    fn coord(&mut self) -> Option<f64> {
        let b = self.byte()?;
        Some(if b >= 250 { f64::from(b) * 1e6 - 1e8 } else { f64::from(b) / 10.0 - 2.0 })
    }
}

fn edit(world: &World, b: &mut Bytes) -> Option<Edit> {
    let fixtures: Vec<String> = world.layout.fixtures.iter().map(|f| f.name.clone()).collect();
    let objects: Vec<(String, String)> =
        world.objects.iter().map(|o| (o.name.clone(), o.class.clone())).collect();
    let robots = world.robot_ids();
    Some(match b.byte()? % 8 {
        0 => Edit::MoveFixture { fixture: b.pick(&fixtures)?.clone(), x: b.coord()?, y: b.coord()? },
        1 => Edit::AddFixture {
            class: b.pick(addable_fixtures(world.kind))?.to_string(),
            x: b.coord()?,
            y: b.coord()?,
        },
        2 => Edit::RemoveFixture { fixture: b.pick(&fixtures)?.clone() },
        3 => Edit::AddObject {
            class: b.pick(addable_objects(world.kind))?.to_string(),
            at: b.pick(&fixtures)?.clone(),
        },
        4 => Edit::RemoveObject { object: b.pick(&objects)?.0.clone() },
        5 => Edit::MoveObject { object: b.pick(&objects)?.0.clone(), to: b.pick(&fixtures)?.clone() },
        6 => {
            let (object, class) = b.pick(&objects)?.clone();
            let state = b.pick(&states_of(world.kind, &class))?.clone();
            Edit::SetState { object, state, on: b.byte()? % 2 == 0 }
        }
        _ => Edit::MoveRobot { robot: b.pick(&robots)?.clone(), to: b.pick(&fixtures)?.clone() },
    })
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let Some(head) = b.byte() else { return };
    let kind = if head % 2 == 0 { WorldKind::Restaurant } else { WorldKind::Home };
    let mut world = World::generate(kind, u64::from(head / 2));
    for _ in 0..16 {
        let Some(e) = edit(&world, &mut b) else { break };
        assert_eq!(e.to_string().parse::<Edit>().map(|p| p.to_string()), Ok(e.to_string()));
        if let Ok(w) = apply(&world, &e) {
            world = w;
        }
    }
    let robots = world.robot_ids();
    let Ok(state) = world.initial_state(&robots) else { return };
    for r in &robots {
        let Ok(resp) = world.responsibilities(r) else { continue };
        for (task, _) in &resp.tasks {
            let text = world.problem_text(&state, task).expect("a task of the world exports");
            if let Err(e) = parse_problem(&Source::new("problem.pddl", &text), kind.domain()) {
                panic!("the exported problem of {task} does not read: {}\n{text}", e.render());
            }
        }
    }
});
