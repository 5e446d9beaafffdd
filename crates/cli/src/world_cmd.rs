//! `courtesy world`: draw a world from a seed, describe it, picture it, export a task as PDDL.

use crate::load::Failure;
use courtesy_core::world::svg;
use courtesy_core::{World, WorldKind};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `world`.
#[derive(clap::Args, Debug)]
pub struct WorldArgs {
    /// `restaurant` or `home`.
    #[arg(long)]
    pub kind: String,
    /// The world's seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// With --export: the task, e.g. `make-pasta` or `serve-food`.
    #[arg(long)]
    pub task: Option<String>,
    /// The task's argument where it has one, e.g. `table1` for `serve-food`.
    #[arg(long)]
    pub arg: Vec<String>,
    /// With --export: the robot the task is for.
    #[arg(long)]
    pub robot: Option<String>,
    /// Robots present (comma-separated); all of the world's by default.
    #[arg(long, value_delimiter = ',')]
    pub robots: Vec<String>,
    /// Write `domain.pddl` and `problem.pddl` for the task from the initial state to this folder.
    #[arg(long)]
    pub export: Option<PathBuf>,
    /// Write a top-down SVG picture of the world to this file.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print the world as JSON.
    #[arg(long)]
    pub json: bool,
}

fn fail(e: impl std::fmt::Display) -> Failure {
    Failure::input(e.to_string())
}

fn write(path: &std::path::Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| Failure::input(format!("cannot write `{}`: {e}", path.display())))
}

/// Runs `world`.
pub fn run(args: &WorldArgs) -> Result<(String, i32), Failure> {
    let kind: WorldKind = args.kind.parse().map_err(fail)?;
    let world = World::generate(kind, args.seed);
    let present = if args.robots.is_empty() { world.robot_ids() } else { args.robots.clone() };
    crate::bench_cmd::check_robots(&world, &present)?;
    let mut out = String::new();
    if let Some(path) = &args.svg {
        write(path, &svg::render(&world, None))?;
        out += &format!("wrote {}\n", path.display());
    }
    if let Some(dir) = &args.export {
        let (Some(task), Some(robot)) = (&args.task, &args.robot) else {
            return Err(Failure::input("--export needs --task and --robot".into()));
        };
        if !present.contains(robot) {
            return Err(Failure::input(format!(
                "robot `{robot}` must be among the robots present ({})",
                present.join(", ")
            )));
        }
        let task = world.task(robot, task, &args.arg).map_err(fail)?;
        let state = world.initial_state(&present).map_err(fail)?;
        let state = world.with_acting(&state, robot).map_err(fail)?;
        std::fs::create_dir_all(dir)
            .map_err(|e| Failure::input(format!("cannot create `{}`: {e}", dir.display())))?;
        write(&dir.join("domain.pddl"), kind.domain_text())?;
        write(&dir.join("problem.pddl"), &world.problem_text(&state, &task).map_err(fail)?)?;
        out +=
            &format!("wrote {0}/domain.pddl and {0}/problem.pddl for `{task}` by {robot}\n", dir.display());
    }
    if args.json {
        return Ok((serde_json::to_string_pretty(&json!(world)).expect("json") + "\n", 0));
    }
    if out.is_empty() {
        out += &format!("{} world, seed {}\n", kind.name(), args.seed);
        for room in &world.layout.rooms {
            let fixtures: Vec<&str> = world
                .layout
                .fixtures
                .iter()
                .filter(|f| world.layout.rooms[f.room].name == room.name)
                .map(|f| f.name.as_str())
                .collect();
            out += &format!(
                "  {} ({:.1} x {:.1} m): {}\n",
                room.name,
                room.max.x - room.min.x,
                room.max.y - room.min.y,
                fixtures.join(", ")
            );
        }
        for r in &world.robots {
            out += &format!("  robot {}: {}\n", r.id, r.description);
            for (t, p) in &world.responsibilities(&r.id).map_err(fail)?.tasks {
                out += &format!("    {p:.3}  {t}\n");
            }
        }
        out += &format!(
            "  objects: {}\n",
            world.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>().join(", ")
        );
    }
    Ok((out, 0))
}
