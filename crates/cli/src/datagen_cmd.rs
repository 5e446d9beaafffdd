//! `courtesy datagen`: labelled scene graphs for training a robot's estimator (see
//! `courtesy_core::run::dataset` for how states are drawn and the file format).
//!
//! Work goes in chunks, each written to `<out>.parts/` as soon as it is done, so a run that is
//! interrupted carries on where it stopped; the chunks are then joined into `<out>`.

use crate::load::Failure;
use crate::shard::Shard;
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
    /// Make only shard K of N of the chunks (K from 1): those whose number is K-1 modulo N,
    /// into `<out>.parts/`, without joining them. Join with `--merge`, or by running the same
    /// command without `--shard` where every shard wrote into one `<out>.parts/`.
    #[arg(long, conflicts_with = "merge")]
    pub shard: Option<Shard>,
    /// Make nothing: join the chunks that shards of this same command left in these `.parts`
    /// folders into `--out`, exactly the file an unsharded run writes. A folder of other
    /// settings, a missing chunk or one found twice is refused, by name.
    #[arg(long, num_args = 1.., value_name = "PARTS_DIR")]
    pub merge: Vec<PathBuf>,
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
    let chunks = args.states.div_ceil(args.chunk);
    if let Some(shard) = args.shard {
        if shard.share_of(chunks as u64) == 0 {
            return Err(input(format!(
                "--shard {shard}: {} states make {chunks} chunks of --chunk {}, none of them shard {shard}'s; cut them into at most {chunks} shards",
                args.states, args.chunk
            )));
        }
    }
    if !args.merge.is_empty() {
        return merge(args, &info, &stamp, chunks);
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
    let clock = Instant::now();
    let mut made = 0usize;
    let unit = if args.candidate_groups { "groups" } else { "states" };
    for c in 0..chunks {
        let path = part_path(&parts, c);
        let range = c * args.chunk..((c + 1) * args.chunk).min(args.states);
        if path.exists() || args.shard.is_some_and(|s| !s.holds(c as u64)) {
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
    if let Some(shard) = args.shard {
        let mine = shard.share_of(chunks as u64);
        return Ok((
            format!(
                "shard {shard}: its {mine} of {chunks} chunks are in {} ({made} {unit} made by this run in {:.1} s); when every shard is done, join them with the same command and --merge <each shard's .parts folder> instead of --shard\n",
                parts.display(),
                clock.elapsed().as_secs_f64()
            ),
            0,
        ));
    }
    let paths: Vec<PathBuf> = (0..chunks).map(|c| part_path(&parts, c)).collect();
    let summary = join(args, &info, &paths, made, clock)?;
    fs::remove_dir_all(&parts).map_err(|e| input(format!("{}: {e}", parts.display())))?;
    Ok((summary, 0))
}

/// `--merge`: the chunks in the shards' `.parts` folders joined into `--out`.
fn merge(
    args: &DatagenArgs,
    info: &DatasetInfo,
    stamp: &str,
    chunks: usize,
) -> Result<(String, i32), Failure> {
    for dir in &args.merge {
        let file = dir.join("settings");
        let found = fs::read_to_string(&file).map_err(|e| {
            input(format!("--merge `{}`: no settings file ({e}): not a datagen .parts folder", dir.display()))
        })?;
        if found.trim() != stamp {
            return Err(input(format!(
                "--merge `{}` holds chunks of another run ({}), not of this command ({stamp})",
                dir.display(),
                found.trim()
            )));
        }
    }
    let mut paths = Vec::new();
    for c in 0..chunks {
        let name = part_path(Path::new(""), c);
        let found: Vec<PathBuf> = args.merge.iter().map(|d| d.join(&name)).filter(|p| p.exists()).collect();
        match found.as_slice() {
            [one] => paths.push(one.clone()),
            [] => {
                return Err(input(format!(
                    "chunk {c} (`{}`) is in none of the --merge folders: the shard that makes it (the K with K-1 = {c} modulo N) has not finished, or its folder is not among them",
                    name.display()
                )))
            }
            [a, b, ..] => {
                return Err(input(format!(
                    "chunk {c} is in two folders, `{}` and `{}`: merge each shard once",
                    a.display(),
                    b.display()
                )))
            }
        }
    }
    let summary = join(args, info, &paths, 0, Instant::now())?;
    Ok((summary, 0))
}

/// Joins the chunk files `paths`, in order, into `--out`; the samples and what to print.
fn join(
    args: &DatagenArgs,
    info: &DatasetInfo,
    paths: &[PathBuf],
    made: usize,
    clock: Instant,
) -> Result<String, Failure> {
    let unit = if args.candidate_groups { "groups" } else { "states" };
    let mut all = Vec::new();
    for path in paths {
        let bytes = fs::read(path).map_err(|e| input(format!("{}: {e}", path.display())))?;
        let (_, samples) = dataset::decode(&bytes).map_err(|e| input(format!("{}: {e}", path.display())))?;
        all.extend(samples);
    }
    fs::write(&args.out, dataset::encode(info, &all))
        .map_err(|e| input(format!("{}: {e}", args.out.display())))?;
    let labels: Vec<f32> = all.iter().map(|s| s.label).collect();
    let mean = labels.iter().sum::<f32>() / labels.len() as f32;
    let worlds = all.iter().map(|s| s.world_seed).collect::<std::collections::BTreeSet<_>>().len();
    let groups = all.iter().map(|s| s.group).collect::<std::collections::BTreeSet<_>>().len();
    let in_groups =
        if args.candidate_groups { format!(" in {groups} candidate groups") } else { String::new() };
    let summary = format!(
            "wrote {}: {} states{in_groups} of {} worlds, robot {}, V_ap mean {mean:.1} s (min {:.1}, max {:.1}); {made} {unit} made by this run in {:.1} s\n",
            args.out.display(),
            all.len(),
            worlds,
            args.robot,
            labels.iter().copied().fold(f32::INFINITY, f32::min),
            labels.iter().copied().fold(f32::NEG_INFINITY, f32::max),
            clock.elapsed().as_secs_f64()
        );
    Ok(summary)
}
