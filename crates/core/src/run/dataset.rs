//! Training data for the learned estimators: scene graphs of states labelled with the oracle's
//! anticipatory cost `V_ap^r(s)`, and the file format the trainer reads.
//!
//! **Sampling** ([`sample`]). Sample `i` of a run with seed `S` lives in the world of seed
//! `S + i / states_per_world`, so a split by world seed keeps test worlds out of training. Its
//! state is drawn the way the planner meets states: the world's objects randomly re-placed and
//! re-dirtied (through [`crate::world::edit`], so only legal placements), a random subset of the robots
//! present (always the labelled one), then a random number of tasks of the present robots
//! planned from there by a policy drawn from [`POLICY_MIX`] — myopic, selfish or courteous, the
//! anticipatory ones with the shipped learned estimators (cheap, and the planner that will use
//! the models is the one whose states they must know). Everything depends only on (seed, i).
//!
//! **Format** ([`encode`] / [`decode`]): [safetensors](https://huggingface.co/docs/safetensors)
//! — an 8-byte little-endian header length, a JSON header, raw little-endian tensors — read and
//! written by the `safetensors` crate (which checks the offsets), so that Python reads it with
//! `safetensors.numpy.load_file`. Tensors, for `G`
//! graphs of `N` nodes in all with `F` features and `E` edges:
//!
//! | name | dtype | shape | meaning |
//! |---|---|---|---|
//! | `features` | F32 | [N, F] | node features, graphs one after another |
//! | `node_offsets` | I64 | [G + 1] | graph g's nodes are rows `node_offsets[g]..node_offsets[g+1]` |
//! | `edges` | I64 | [E, 2] | undirected edges, node indices local to their graph |
//! | `edge_offsets` | I64 | [G + 1] | graph g's edges are rows `edge_offsets[g]..edge_offsets[g+1]` |
//! | `labels` | F32 | `[G]` | `V_ap^r(s)` in seconds |
//! | `world_seeds` | I64 | `[G]` | the world each state is from (split by this) |
//! | `groups` | I64 | `[G]` | the sample index a state comes from: the candidates of one step share it |
//!
//! **Candidate groups** ([`candidate_group`], `courtesy datagen --candidate-groups`). What the planner asks
//! of an estimator is to tell apart the candidates of one step, whose ends differ by where one
//! or two objects were left; a state drawn alone teaches the value of states, not those
//! differences. A group is a sample's state, a task of a robot present drawn there, and the
//! terminal states of every candidate focused sampling finds for it, each with the world's doings
//! between tasks applied (what the estimator is asked), labelled by the oracle. The trainer adds
//! a loss on the label differences within a group (`models/train/train.py --pair-weight`). A
//! file without `groups` (written before them) reads as groups of one.
//!
//! The header's `__metadata__` holds `format` (`courtesy-scene-graphs/1`), `schema_version`,
//! `features` (comma-separated names), `world`, `robot`, `seed`.

use crate::anticipatory_cost::scene_graph::{scene_graph, FeatureSchema};
use crate::anticipatory_cost::{Estimator, EstimatorKind, OracleEstimator};
use crate::cost::seconds;
use crate::error::CoreError;
use crate::focused_sampling::{focused_sampling, SamplingOptions};
use crate::planning::plan_task;
use crate::policy::PolicyKind;
use crate::run::session::Session;
use crate::world::edit::{self, Edit};
use crate::world::gen::rng;
use crate::world::{World, WorldKind};
use courtesy_planner::State;
use rand::Rng;
use safetensors::tensor::TensorView;
use safetensors::{Dtype, SafeTensors};
use std::collections::{BTreeMap, HashMap};

/// The format's name in the file's metadata.
pub const FORMAT: &str = "courtesy-scene-graphs/1";

/// States drawn from each world by default.
pub const STATES_PER_WORLD: usize = 20;

/// Most tasks planned after re-placing (0 to this many, uniformly).
const MAX_TASKS: usize = 8;

/// The policies that plan the tasks leading to a sample's state, one drawn uniformly per
/// sample, with the estimator each uses. Myopic plans leave objects where the tasks put them;
/// anticipatory ones leave them where the estimators thought best, which is where a courteous
/// planner's candidates end.
pub const POLICY_MIX: [(PolicyKind, EstimatorKind); 3] = [
    (PolicyKind::Myopic, EstimatorKind::Oracle),
    (PolicyKind::Selfish, EstimatorKind::Learned),
    (PolicyKind::Courteous, EstimatorKind::Learned),
];

/// One labelled state.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The world's seed.
    pub world_seed: u64,
    /// Node features, row-major (nodes × schema width).
    pub features: Vec<f32>,
    /// Undirected edges between node indices.
    pub edges: Vec<(usize, usize)>,
    /// `V_ap^r(s)` in seconds.
    pub label: f32,
    /// The sample index it comes from; the candidate ends of one step share it.
    pub group: u64,
}

/// What a data set is of.
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetInfo {
    /// The world kind.
    pub kind: WorldKind,
    /// The robot whose anticipatory cost labels the states.
    pub robot: String,
    /// The run's seed.
    pub seed: u64,
}

/// A sample's world, its robots present, and the state reached there.
struct Reached {
    world_seed: u64,
    world: World,
    present: Vec<String>,
    state: State,
}

/// The state of sample `index` of the run (`kind`, `robot`, `seed`), from the world of seed
/// `seed + index / per_world`, and the random stream that drew it (for what comes next).
fn reach(
    kind: WorldKind,
    robot: &str,
    seed: u64,
    index: usize,
    per_world: usize,
    most_present: Option<usize>,
) -> Result<(Reached, impl Rng), CoreError> {
    let world_seed = seed.wrapping_add((index / per_world.max(1)) as u64);
    let base = World::generate(kind, world_seed);
    base.robot(robot)?;
    let mut r = rng(seed ^ 0x5eed_da7a, index as u64);
    let world = scramble(&base, &mut r);
    let mut present: Vec<String> =
        world.robot_ids().into_iter().filter(|id| id == robot || r.random_bool(0.5)).collect();
    if present.is_empty() {
        present.push(robot.to_string());
    }
    // Fewer robots present, for models that must carry over to more (the paper's modularity):
    // others leave at random until only `most` remain, the labelled robot among them.
    while most_present.is_some_and(|most| present.len() > most.max(1)) {
        let others: Vec<usize> = (0..present.len()).filter(|&i| present[i] != robot).collect();
        present.remove(others[r.random_range(0..others.len())]);
    }
    let (policy, estimator) = POLICY_MIX[r.random_range(0..POLICY_MIX.len())];
    let mut session =
        Session::new(world.clone(), present.clone(), &[policy], estimator, SamplingOptions::default())?;
    for _ in 0..r.random_range(0..=MAX_TASKS) {
        let who = &present[r.random_range(0..present.len())];
        let task = world.responsibilities(who)?.draw(r.random::<f64>()).clone();
        session.step_track(0, &task)?;
    }
    let state = session.state(0).clone();
    Ok((Reached { world_seed, world, present, state }, r))
}

/// `states`, labelled by the oracle's `V_ap` of `robot`, as samples of `group`.
fn labelled(
    world: &World,
    world_seed: u64,
    robot: &str,
    states: &[State],
    group: u64,
) -> Result<Vec<Sample>, CoreError> {
    let labels = OracleEstimator::new(world)?.anticipatory_costs(states, &[robot.to_string()])?;
    states
        .iter()
        .zip(labels)
        .map(|(state, label)| {
            let graph = scene_graph(world, state, FeatureSchema::shipped())?;
            // The file holds seconds.
            Ok(Sample {
                world_seed,
                features: graph.feature_matrix(),
                edges: graph.edge_list(),
                label: seconds(label[0]) as f32,
                group,
            })
        })
        .collect()
}

/// The labelled state `index` of the run (`kind`, `robot`, `seed`), from the world of seed
/// `seed + index / per_world`, with at most `most_present` robots present (any number if none).
pub fn sample(
    kind: WorldKind,
    robot: &str,
    seed: u64,
    index: usize,
    per_world: usize,
    most_present: Option<usize>,
) -> Result<Sample, CoreError> {
    let (at, _) = reach(kind, robot, seed, index, per_world, most_present)?;
    let mut one = labelled(&at.world, at.world_seed, robot, std::slice::from_ref(&at.state), index as u64)?;
    Ok(one.remove(0))
}

/// The candidate group `index` of the run (see the module documentation): from sample
/// `index`'s state, a task of a robot present drawn from its responsibilities, and every
/// candidate focused sampling (the default options) finds for it, the base plan first; each
/// end, after the world's doings between tasks, labelled with `robot`'s `V_ap`. A task that
/// has no plan, or whose goal already holds, gives the state alone (a group of one).
pub fn candidate_group(
    kind: WorldKind,
    robot: &str,
    seed: u64,
    index: usize,
    per_world: usize,
    most_present: Option<usize>,
) -> Result<Vec<Sample>, CoreError> {
    let (at, mut r) = reach(kind, robot, seed, index, per_world, most_present)?;
    let world = &at.world;
    let actor = &at.present[r.random_range(0..at.present.len())];
    let task = world.responsibilities(actor)?.draw(r.random::<f64>()).clone();
    let (start, _) = world.start_of(&world.with_acting(&at.state, actor)?, &task)?;
    let goal = world.goal(&task)?;
    let grounded = world.grounded()?;
    let ends = match plan_task(&grounded, &start, &goal) {
        Ok(base) if !base.ops.is_empty() => {
            let (candidates, _) =
                focused_sampling(world, &grounded, &start, &goal, &base, &SamplingOptions::default());
            candidates
                .iter()
                .map(|c| Ok(world.between_tasks(&c.end)?.0))
                .collect::<Result<Vec<_>, CoreError>>()?
        }
        _ => vec![at.state.clone()],
    };
    labelled(world, at.world_seed, robot, &ends, index as u64)
}

/// `world` with a few objects moved to random fixtures and a few dishes made dirty or clean;
/// edits the world refuses (the stove taken, a fixture nobody reaches) are skipped.
fn scramble(world: &World, r: &mut impl Rng) -> World {
    let mut w = world.clone();
    if w.objects.is_empty() {
        return w;
    }
    for _ in 0..r.random_range(0..=4) {
        let o = &w.objects[r.random_range(0..w.objects.len())];
        let f = &w.layout.fixtures[r.random_range(0..w.layout.fixtures.len())];
        let e = Edit::MoveObject { object: o.name.clone(), to: f.name.clone() };
        if let Ok(next) = edit::apply(&w, &e) {
            w = next;
        }
    }
    for _ in 0..r.random_range(0..=3) {
        let o = &w.objects[r.random_range(0..w.objects.len())];
        if edit::states_of(w.kind, &o.class).iter().any(|s| s == "dirty") {
            let e = Edit::SetState { object: o.name.clone(), state: "dirty".into(), on: r.random_bool(0.5) };
            if let Ok(next) = edit::apply(&w, &e) {
                w = next;
            }
        }
    }
    w
}

fn le_f32(v: impl IntoIterator<Item = f32>) -> Vec<u8> {
    v.into_iter().flat_map(f32::to_le_bytes).collect()
}

fn le_i64(v: impl IntoIterator<Item = i64>) -> Vec<u8> {
    v.into_iter().flat_map(i64::to_le_bytes).collect()
}

/// The samples as a safetensors file (see the module documentation).
pub fn encode(info: &DatasetInfo, samples: &[Sample]) -> Vec<u8> {
    let schema = FeatureSchema::shipped();
    let width = schema.width();
    let nodes: usize = samples.iter().map(|s| s.features.len() / width).sum();
    let edges: usize = samples.iter().map(|s| s.edges.len()).sum();
    let offsets = |count: &dyn Fn(&Sample) -> usize| -> Vec<i64> {
        std::iter::once(0)
            .chain(samples.iter().scan(0i64, |acc, s| {
                *acc += count(s) as i64;
                Some(*acc)
            }))
            .collect()
    };
    let g = samples.len();
    let tensors: [(&str, Dtype, Vec<usize>, Vec<u8>); 7] = [
        (
            "features",
            Dtype::F32,
            vec![nodes, width],
            le_f32(samples.iter().flat_map(|s| s.features.iter().copied())),
        ),
        ("node_offsets", Dtype::I64, vec![g + 1], le_i64(offsets(&|s| s.features.len() / width))),
        (
            "edges",
            Dtype::I64,
            vec![edges, 2],
            le_i64(samples.iter().flat_map(|s| s.edges.iter().flat_map(|&(a, b)| [a as i64, b as i64]))),
        ),
        ("edge_offsets", Dtype::I64, vec![g + 1], le_i64(offsets(&|s| s.edges.len()))),
        ("labels", Dtype::F32, vec![g], le_f32(samples.iter().map(|s| s.label))),
        ("world_seeds", Dtype::I64, vec![g], le_i64(samples.iter().map(|s| s.world_seed as i64))),
        ("groups", Dtype::I64, vec![g], le_i64(samples.iter().map(|s| s.group as i64))),
    ];
    let views = tensors.iter().map(|(name, dtype, shape, bytes)| {
        (*name, TensorView::new(*dtype, shape.clone(), bytes).expect("a shape that fits its bytes"))
    });
    let metadata = HashMap::from([
        ("format".to_string(), FORMAT.to_string()),
        ("schema_version".to_string(), schema.version.to_string()),
        ("features".to_string(), schema.features.join(",")),
        ("world".to_string(), info.kind.name().to_string()),
        ("robot".to_string(), info.robot.clone()),
        ("seed".to_string(), info.seed.to_string()),
    ]);
    let bytes = safetensors::serialize(views, Some(metadata)).expect("tensors that fit in memory");
    canonical_header(&bytes)
}

/// `bytes` with the header's keys sorted: the crate writes the `__metadata__` map in hash
/// order, which changes from run to run, and the same samples must give the same file.
fn canonical_header(bytes: &[u8]) -> Vec<u8> {
    let len = u64::from_le_bytes(bytes[..8].try_into().expect("a header length")) as usize;
    let header: BTreeMap<String, BTreeMap<String, serde_json::Value>> =
        serde_json::from_slice(&bytes[8..8 + len]).expect("the crate's own header");
    let mut text = serde_json::to_string(&header).expect("a JSON header");
    // Tensors start 8-byte aligned, as safetensors readers prefer (and the crate writes).
    while (8 + text.len()) % 8 != 0 {
        text.push(' ');
    }
    let mut out = (text.len() as u64).to_le_bytes().to_vec();
    out.extend_from_slice(text.as_bytes());
    out.extend_from_slice(&bytes[8 + len..]);
    out
}

fn bad(why: impl Into<String>) -> CoreError {
    CoreError::Schema(format!("not a {FORMAT} file: {}", why.into()))
}

/// Reads what [`encode`] wrote; a file of another format, schema or layout is refused, saying why.
pub fn decode(bytes: &[u8]) -> Result<(DatasetInfo, Vec<Sample>), CoreError> {
    let file = SafeTensors::deserialize(bytes).map_err(|e| bad(e.to_string()))?;
    let (_, header) = SafeTensors::read_metadata(bytes).map_err(|e| bad(e.to_string()))?;
    let no_metadata = HashMap::new();
    let meta = header.metadata().as_ref().unwrap_or(&no_metadata);
    let field = |key: &str| meta.get(key).map_or("", String::as_str);
    if field("format") != FORMAT {
        return Err(bad(format!("format is {:?}", field("format"))));
    }
    let schema = FeatureSchema::shipped();
    if field("schema_version") != schema.version.to_string() {
        return Err(bad(format!(
            "schema version {:?} (this program: {})",
            field("schema_version"),
            schema.version
        )));
    }
    let kind: WorldKind = field("world").parse()?;
    let robot = field("robot").to_string();
    let seed = field("seed").parse().map_err(|_| bad("no seed"))?;
    let tensor = |name: &str, dtype: Dtype| -> Result<&[u8], CoreError> {
        let t = file.tensor(name).map_err(|_| bad(format!("no `{name}`")))?;
        if t.dtype() != dtype {
            return Err(bad(format!("`{name}` is not {dtype:?}")));
        }
        Ok(t.data())
    };
    let f32s = |b: &[u8]| -> Vec<f32> {
        b.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().expect("4"))).collect()
    };
    let i64s = |b: &[u8]| -> Vec<i64> {
        b.chunks_exact(8).map(|c| i64::from_le_bytes(c.try_into().expect("8"))).collect()
    };
    let features = f32s(tensor("features", Dtype::F32)?);
    let node_offsets = i64s(tensor("node_offsets", Dtype::I64)?);
    let edges = i64s(tensor("edges", Dtype::I64)?);
    let edge_offsets = i64s(tensor("edge_offsets", Dtype::I64)?);
    let labels = f32s(tensor("labels", Dtype::F32)?);
    let seeds = i64s(tensor("world_seeds", Dtype::I64)?);
    let g = labels.len();
    // Files written before candidate groups hold none: each state is a group of its own.
    let groups = match file.tensor("groups") {
        Ok(_) => i64s(tensor("groups", Dtype::I64)?),
        Err(_) => (0..g as i64).collect(),
    };
    if node_offsets.len() != g + 1 || edge_offsets.len() != g + 1 || seeds.len() != g || groups.len() != g {
        return Err(bad("tensor lengths disagree"));
    }
    let width = schema.width();
    let mut samples = Vec::with_capacity(g);
    for i in 0..g {
        let (n0, n1) = (node_offsets[i] as usize * width, node_offsets[i + 1] as usize * width);
        let (e0, e1) = (edge_offsets[i] as usize * 2, edge_offsets[i + 1] as usize * 2);
        let feats = features.get(n0..n1).ok_or_else(|| bad("node offsets past the features"))?;
        let es = edges.get(e0..e1).ok_or_else(|| bad("edge offsets past the edges"))?;
        samples.push(Sample {
            world_seed: seeds[i] as u64,
            features: feats.to_vec(),
            edges: es.chunks_exact(2).map(|c| (c[0] as usize, c[1] as usize)).collect(),
            label: labels[i],
            group: groups[i] as u64,
        });
    }
    Ok((DatasetInfo { kind, robot, seed }, samples))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg_attr(not(feature = "shipped-models"), ignore = "the policy mix plans with the shipped models")]
    fn samples_are_labelled_by_the_oracle_and_depend_only_on_seed_and_index() {
        let a = sample(WorldKind::Restaurant, "cook", 7, 3, 2, None).unwrap();
        let b = sample(WorldKind::Restaurant, "cook", 7, 3, 2, None).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.world_seed, 8, "index 3 with 2 states per world is in the second world");
        assert!(a.label > 0.0, "the cook always has work to expect");
        let other = sample(WorldKind::Restaurant, "cook", 7, 2, 2, None).unwrap();
        assert_eq!(other.world_seed, 8);
        assert_ne!(a.features, other.features, "two states of one world differ");
        assert!(sample(WorldKind::Restaurant, "chef", 7, 0, 2, None).is_err());
    }

    #[test]
    #[cfg_attr(not(feature = "shipped-models"), ignore = "the policy mix plans with the shipped models")]
    fn a_candidate_group_is_the_ends_of_one_steps_candidates_labelled_by_the_oracle() {
        let groups: Vec<Vec<Sample>> = (0..6)
            .map(|i| candidate_group(WorldKind::Restaurant, "cleaner", 11, i, 3, None).unwrap())
            .collect();
        assert_eq!(groups[4], candidate_group(WorldKind::Restaurant, "cleaner", 11, 4, 3, None).unwrap());
        for (i, g) in groups.iter().enumerate() {
            assert!(!g.is_empty());
            assert!(g.iter().all(|s| s.group == i as u64 && s.world_seed == 11 + i as u64 / 3));
        }
        let big =
            groups.iter().find(|g| g.len() > 1).expect("some step has candidates besides its base plan");
        assert!(big.windows(2).any(|w| w[0].features != w[1].features), "candidates end in different states");
        // The labels are the oracle's on each end, as `sample` labels a state.
        let (at, _) = reach(WorldKind::Restaurant, "cleaner", 11, 0, 3, None).unwrap();
        let alone = sample(WorldKind::Restaurant, "cleaner", 11, 0, 3, None).unwrap();
        let again =
            labelled(&at.world, at.world_seed, "cleaner", std::slice::from_ref(&at.state), 0).unwrap();
        assert_eq!(again, vec![alone]);
    }

    #[test]
    #[cfg_attr(not(feature = "shipped-models"), ignore = "the policy mix plans with the shipped models")]
    fn at_most_two_robots_present_keeps_the_labelled_one_and_changes_nothing_else() {
        let mut trimmed = 0;
        for i in 0..10 {
            let (all, _) = reach(WorldKind::Restaurant, "server", 3, i, 4, None).unwrap();
            let (two, _) = reach(WorldKind::Restaurant, "server", 3, i, 4, Some(2)).unwrap();
            assert!(
                two.present.len() <= 2 && two.present.contains(&"server".to_string()),
                "{:?}",
                two.present
            );
            assert!(two.present.iter().all(|r| all.present.contains(r)));
            if all.present.len() <= 2 {
                assert_eq!(two.state, all.state, "sample {i} needed no trimming");
            } else {
                trimmed += 1;
            }
        }
        assert!(trimmed > 0, "no sample had all three robots present");
    }

    #[test]
    #[cfg_attr(not(feature = "shipped-models"), ignore = "the policy mix plans with the shipped models")]
    fn the_file_reads_back_and_foreign_files_are_refused() {
        let mut samples: Vec<Sample> =
            (0..3).map(|i| sample(WorldKind::Home, "living", 1, i, 2, None).unwrap()).collect();
        samples.extend(candidate_group(WorldKind::Home, "living", 1, 3, 2, None).unwrap());
        let info = DatasetInfo { kind: WorldKind::Home, robot: "living".into(), seed: 1 };
        let bytes = encode(&info, &samples);
        assert_eq!((u64::from_le_bytes(bytes[..8].try_into().unwrap()) + 8) % 8, 0);
        let (back_info, back) = decode(&bytes).unwrap();
        assert_eq!((back_info, back), (info.clone(), samples));
        assert!(decode(&bytes[..4]).is_err());
        // Same length, another format version.
        let at = bytes.windows(FORMAT.len()).position(|w| w == FORMAT.as_bytes()).unwrap();
        let mut other = bytes.clone();
        other[at + FORMAT.len() - 1] = b'9';
        assert!(decode(&other).unwrap_err().to_string().contains("format is \"courtesy-scene-graphs/9\""));
    }
}
