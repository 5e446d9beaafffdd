//! What courtesy looks like in the home (Sec. VI, Fig. 3): the living-room organiser, told to
//! clear the sofa of a piece of trash, carries it to the kitchen's bin — where the kitchen
//! organiser's `dispose-trash` wants it — instead of leaving it on the nearest free surface as
//! the myopic planner does; the selfish planner, counting only its own future tasks, has no
//! reason to. Every scenario is a generated home with two edits (the trash onto the sofa, the
//! bin beside the door to the living room, as in the paper's figure) and a two-task sequence whose second task is the kitchen robot's (so that the first is not
//! the last one, which is planned myopically).

use courtesy_core::world::edit::{apply, Edit};
use courtesy_core::{run_sequence, EstimatorKind, PolicyKind, SamplingOptions, Task, World, WorldKind};

/// Where `item` is at the end of `plan`, if the plan places it.
fn placed_at(plan: &[String], item: &str) -> Option<String> {
    plan.iter()
        .rev()
        .find(|s| s.starts_with("(place ") && s.split_whitespace().nth(2) == Some(item))
        .map(|s| s.trim_end_matches(')').split_whitespace().nth(3).unwrap().to_string())
}

/// Where the living-room robot leaves `item` when it clears the sofa under `policy`.
fn where_it_goes(world: &World, item: &str, tasks: &[Task], policy: PolicyKind) -> String {
    let robots = world.robot_ids();
    let mut policy =
        policy.build(|| EstimatorKind::Oracle.build(world), &SamplingOptions::default()).unwrap();
    let r = run_sequence(world, &robots, tasks, policy.as_mut(), world.seed).unwrap();
    placed_at(&r.steps[0].plan, item).expect("clearing the sofa moves what is on it")
}

/// `world` with the kitchen's bin moved beside the door to the living room, as in the paper's
/// Fig. 3, where the bin is a few steps from the sofa.
fn bin_by_the_door(world: &World) -> World {
    let kitchen = &world.layout.rooms[0];
    let door = world
        .layout
        .doors
        .iter()
        .find(|d| (d.a.x - kitchen.max.x).abs() < 1e-6 && (d.b.x - kitchen.max.x).abs() < 1e-6)
        .expect("the kitchen and the living room share a door");
    let y = (door.a.y + door.b.y) / 2.0;
    for (dx, dy) in [(0.6, 0.0), (0.6, 0.8), (0.6, -0.8), (1.2, 0.0), (0.6, 1.6), (0.6, -1.6)] {
        let edit = format!("mvf:bin:{}:{}", kitchen.max.x - dx, y + dy).parse::<Edit>().unwrap();
        if let Ok(w) = apply(world, &edit) {
            return w;
        }
    }
    panic!("seed {}: no place for the bin by the door", world.seed)
}

const SEEDS: std::ops::Range<u64> = 0..12;

#[test]
fn the_courteous_living_room_robot_puts_the_sofas_trash_in_the_bin() {
    let [mut myopic, mut selfish, mut courteous] = [0, 0, 0];
    for seed in SEEDS {
        let world = World::generate(WorldKind::Home, seed);
        let world = apply(&world, &"mvo:wrapper:sofa".parse::<Edit>().unwrap()).unwrap();
        let world = bin_by_the_door(&world);
        let tasks = [
            world.task("living", "clear-sofa", &[]).unwrap(),
            world.task("kitchen", "dispose-trash", &[]).unwrap(),
        ];
        let in_bin = |policy| usize::from(where_it_goes(&world, "wrapper", &tasks, policy) == "bin");
        myopic += in_bin(PolicyKind::Myopic);
        selfish += in_bin(PolicyKind::Selfish);
        courteous += in_bin(PolicyKind::Courteous);
    }
    // Measured when written: myopic 4, selfish 3, courteous 8 of 12. Where the courteous robot
    // does not make the trip, the kitchen robot's expected saving (a `dispose-trash` is one in
    // four of its tasks) is below the detour.
    assert!(courteous >= 7, "the courteous robot put the wrapper in the bin in only {courteous} of 12 homes");
    assert!(
        courteous >= myopic.max(selfish) + 3,
        "wrapper in the bin: myopic {myopic}, selfish {selfish}, courteous {courteous} of 12"
    );
}
