//! `courtesy datagen`: labelled scene graphs for training a robot's estimator (see
//! `courtesy_core::run::dataset` for how states are drawn and the file format).
//!
//! Work goes in chunks, each written to `<out>.parts/` as soon as it is done, so a run that is
//! interrupted carries on where it stopped; the chunks are then joined into `<out>`.

use crate::load::Failure;
use courtesy_core::run::dataset::{self, DatasetInfo, Sample, STATES_PER_WORLD};
use courtesy_core::{World, WorldKind};
use rayon::prelude::*;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `datagen`.
#[derive(clap::Args, Debug)]
pub struct DatagenArgs {
    /// `restaurant` or `home`.
    #[arg(long)]
    pub world: String,
    /// The robot whose anticipatory cost labels the states, e.g. `cook`.
    #[arg(long)]
    pub robot: String,
    /// How many states (with `--candidate-groups`: how many groups).
    #[arg(long)]
    pub states: usize,
    /// Each sample becomes a candidate group: a task drawn at its state and the end of every
    /// candidate focused sampling finds for it, all labelled, for the trainer's loss on label
    /// differences within a step (`courtesy_core::run::dataset::candidate_group`).
    #[arg(long)]
    pub candidate_groups: bool,
    /// The run's seed: state i comes from the world of seed `seed + i / states-per-world`.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// States drawn from each world.
    #[arg(long, default_value_t = STATES_PER_WORLD)]
    pub states_per_world: usize,
    /// At most this many robots present in a sample's world, the labelled one among them (by
    /// default any number: each other robot is present with probability 1/2). `2` makes data
    /// without the three-robot restaurant, for models meant to carry over to it (modularity).
    #[arg(long)]
    pub most_present: Option<usize>,
    /// States per chunk (the unit of resuming).
    #[arg(long, default_value_t = 200)]
    pub chunk: usize,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// The safetensors file to write.
    #[arg(long)]
    pub out: PathBuf,
}

fn input(e: impl std::fmt::Display) -> Failure {
    Failure::input(e.to_string())
}

fn part_path(dir: &Path, chunk: usize) -> PathBuf {
    dir.join(format!("chunk-{chunk:05}.safetensors"))
}

/// Runs `datagen`.
pub fn run(args: &DatagenArgs) -> Result<(String, i32), Failure> {
    let kind: WorldKind = args.world.parse().map_err(input)?;
    World::generate(kind, args.seed).robot(&args.robot).map_err(input)?;
    if args.states == 0 || args.chunk == 0 || args.states_per_world == 0 {
        return Err(input("--states, --chunk and --states-per-world must be at least 1"));
    }
    crate::load::check_output("--out", &args.out)?;
    let info = DatasetInfo { kind, robot: args.robot.clone(), seed: args.seed };
    let parts = PathBuf::from(format!("{}.parts", args.out.display()));
    let mut stamp =
        format!("{} {} {} {} {}", kind.name(), args.robot, args.seed, args.states_per_world, args.chunk);
    if args.candidate_groups {
        stamp.push_str(" candidate-groups");
    }
    if let Some(most) = args.most_present {
        if most == 0 {
            return Err(input("--most-present must be at least 1 (the labelled robot)"));
        }
        stamp.push_str(&format!(" most-present {most}"));
    }
    fs::create_dir_all(&parts).map_err(|e| input(format!("{}: {e}", parts.display())))?;
    let stamp_file = parts.join("settings");
    match fs::read_to_string(&stamp_file) {
        Ok(old) if old.trim() != stamp => {
            return Err(input(format!(
                "{} holds chunks of another run ({}); remove it or choose another --out",
                parts.display(),
                old.trim()
            )))
        }
        Ok(_) => {}
        Err(_) => {
            fs::write(&stamp_file, &stamp).map_err(|e| input(format!("{}: {e}", stamp_file.display())))?
        }
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(args.threads).build().map_err(input)?;
    let chunks = args.states.div_ceil(args.chunk);
    let clock = Instant::now();
    let mut made = 0usize;
    let unit = if args.candidate_groups { "groups" } else { "states" };
    for c in 0..chunks {
        let path = part_path(&parts, c);
        let range = c * args.chunk..((c + 1) * args.chunk).min(args.states);
        if path.exists() {
            continue;
        }
        let groups: Vec<Vec<Sample>> = pool
            .install(|| {
                range
                    .clone()
                    .into_par_iter()
                    .map(|i| {
                        let (seed, per_world, most) = (args.seed, args.states_per_world, args.most_present);
                        if args.candidate_groups {
                            dataset::candidate_group(kind, &args.robot, seed, i, per_world, most)
                        } else {
                            dataset::sample(kind, &args.robot, seed, i, per_world, most).map(|s| vec![s])
                        }
                    })
                    .collect::<Result<_, _>>()
            })
            .map_err(input)?;
        made += groups.len();
        let samples: Vec<Sample> = groups.into_iter().flatten().collect();
        let tmp = path.with_extension("tmp");
        fs::write(&tmp, dataset::encode(&info, &samples))
            .map_err(|e| input(format!("{}: {e}", tmp.display())))?;
        fs::rename(&tmp, &path).map_err(|e| input(format!("{}: {e}", path.display())))?;
        let rate = made as f64 / clock.elapsed().as_secs_f64().max(1e-9);
        let left = args.states - range.end;
        eprint!(
            "\rdatagen: {}/{} {unit} ({:.0}%), {rate:.1} {unit}/s, about {:.0} s left   ",
            range.end,
            args.states,
            100.0 * range.end as f64 / args.states as f64,
            left as f64 / rate
        );
    }
    eprintln!();
    let mut all = Vec::new();
    for c in 0..chunks {
        let path = part_path(&parts, c);
        let bytes = fs::read(&path).map_err(|e| input(format!("{}: {e}", path.display())))?;
        let (_, samples) = dataset::decode(&bytes).map_err(|e| input(format!("{}: {e}", path.display())))?;
        all.extend(samples);
    }
    fs::write(&args.out, dataset::encode(&info, &all))
        .map_err(|e| input(format!("{}: {e}", args.out.display())))?;
    fs::remove_dir_all(&parts).map_err(|e| input(format!("{}: {e}", parts.display())))?;
    let labels: Vec<f32> = all.iter().map(|s| s.label).collect();
    let mean = labels.iter().sum::<f32>() / labels.len() as f32;
    let worlds = all.iter().map(|s| s.world_seed).collect::<std::collections::BTreeSet<_>>().len();
    let groups = all.iter().map(|s| s.group).collect::<std::collections::BTreeSet<_>>().len();
    let in_groups =
        if args.candidate_groups { format!(" in {groups} candidate groups") } else { String::new() };
    Ok((
        format!(
            "wrote {}: {} states{in_groups} of {} worlds, robot {}, V_ap mean {mean:.1} s (min {:.1}, max {:.1}); {made} {unit} made by this run in {:.1} s\n",
            args.out.display(),
            all.len(),
            worlds,
            args.robot,
            labels.iter().copied().fold(f32::INFINITY, f32::min),
            labels.iter().copied().fold(f32::NEG_INFINITY, f32::max),
            clock.elapsed().as_secs_f64()
        ),
        0,
    ))
}
