//! The learned estimator of anticipatory cost (paper Sec. V-B): one GNN per robot over the scene
//! graph of a state, trained offline on oracle labels (`models/train`) and run here by
//! `tract-onnx`, natively and in the browser alike.
//!
//! A model takes padded batches — `x` [B, N, F] node features, `adj` [B, N, N] adjacency,
//! `mask` [B, N] real nodes — and gives `V_ap` in seconds, `[B]`. All candidate states of a step
//! go through in one call per robot. A model records the feature-schema version it was trained
//! with; one made for another schema, world, robot or feature count is refused on load.

use crate::anticipatory_cost::scene_graph::{node_count_of, scene_graph, FeatureSchema};
use crate::anticipatory_cost::Estimator;
use crate::cost::tenths;
use crate::error::CoreError;
use crate::workers::StepWorkers;
use crate::world::{World, WorldKind};
use courtesy_planner::State;
use std::collections::HashMap;
use tract_onnx::prelude::*;

type Plan = std::sync::Arc<TypedSimplePlan>;

/// How far tract's output may lie from PyTorch's on a parity fixture: 1e-4 s plus 1e-5 of the
/// value. Both run f32 but sum in different orders, so the gap grows with the value (one ULP of
/// f32 is ~1.5e-5 at 150 s); an absolute bound alone fails a correct model with large outputs.
pub const PARITY_ABSOLUTE: f32 = 1e-4;
/// See [`PARITY_ABSOLUTE`].
pub const PARITY_RELATIVE: f32 = 1e-5;

/// Whether tract's `got` agrees with PyTorch's `want` within the parity tolerance; a value that is
/// not finite never does.
pub fn within_parity(got: f32, want: f32) -> bool {
    got.is_finite() && (got - want).abs() <= PARITY_ABSOLUTE + PARITY_RELATIVE * want.abs()
}

/// The models built into this program, by (world, robot): all of `models/` with the
/// `shipped-models` feature (the default), none without it (the web app fetches its world's
/// models instead of carrying both worlds' in its wasm module).
#[cfg(feature = "shipped-models")]
pub fn shipped_model(kind: WorldKind, robot: &str) -> Option<&'static [u8]> {
    Some(match (kind, robot) {
        (WorldKind::Restaurant, "cook") => include_bytes!("../../../../models/restaurant/cook.onnx"),
        (WorldKind::Restaurant, "server") => include_bytes!("../../../../models/restaurant/server.onnx"),
        (WorldKind::Restaurant, "cleaner") => include_bytes!("../../../../models/restaurant/cleaner.onnx"),
        (WorldKind::Home, "kitchen") => include_bytes!("../../../../models/home/kitchen.onnx"),
        (WorldKind::Home, "living") => include_bytes!("../../../../models/home/living.onnx"),
        _ => return None,
    })
}

/// The models built into this program: none in this build (`shipped-models` is off).
#[cfg(not(feature = "shipped-models"))]
pub fn shipped_model(_kind: WorldKind, _robot: &str) -> Option<&'static [u8]> {
    None
}

/// Where `robot`'s model of a `kind` world lives, relative to `models/` (and to the web app's
/// root, which serves a copy of that folder).
pub fn model_path(kind: WorldKind, robot: &str) -> String {
    format!("models/{}/{robot}.onnx", kind.name())
}

/// One robot's model, ready to run.
///
/// tract's plan for concrete sizes runs 1.4-1.5x faster than its plan for symbolic ones
/// (`courtesy model --throughput`: 1.6 against 2.3-2.5 ms for 12 graphs of 33 nodes), and a
/// world's graphs all have one node count and a step a dozen candidates at most, so the model
/// is kept typed but symbolic, and a plan is made (a few ms) and kept for each batch size and
/// node count met.
pub struct RobotModel {
    /// The decluttered model with symbolic `batch` and `nodes`.
    typed: TypedModel,
    batch: Symbol,
    nodes: Symbol,
    /// Optimised plans by (batch, nodes).
    plans: std::sync::Mutex<HashMap<(usize, usize), Plan>>,
    robot: String,
}

fn property(model: &InferenceModel, key: &str) -> Option<String> {
    model
        .properties
        .get(&format!("onnx.metadata_props.{key}"))
        .and_then(|t| t.to_plain_array_view::<String>().ok().and_then(|v| v.iter().next().cloned()))
}

impl RobotModel {
    /// Loads `robot`'s model of a `kind` world from ONNX bytes, checking what it was made for.
    pub fn from_bytes(kind: WorldKind, robot: &str, bytes: &[u8]) -> Result<RobotModel, CoreError> {
        let bad = |why: String| CoreError::Model { robot: robot.to_string(), reason: why };
        let model = tract_onnx::onnx()
            .model_for_read(&mut std::io::Cursor::new(bytes))
            .map_err(|e| bad(format!("not a readable ONNX model: {e}")))?;
        let schema = FeatureSchema::shipped();
        let version = property(&model, "courtesy_schema_version");
        if version.as_deref() != Some(schema.version.to_string().as_str()) {
            return Err(bad(format!(
                "made for feature schema version {}, this program uses version {}: train it again",
                version.unwrap_or_else(|| "(none)".into()),
                schema.version
            )));
        }
        for (key, want) in [("courtesy_world", kind.name()), ("courtesy_robot", robot)] {
            let got = property(&model, key).unwrap_or_default();
            if got != want {
                return Err(bad(format!("made for {} `{got}`, not `{want}`", &key["courtesy_".len()..])));
            }
        }
        let features = property(&model, "courtesy_features").and_then(|f| f.parse::<usize>().ok());
        if features != Some(schema.width()) {
            return Err(bad(format!(
                "expects {features:?} features per node, the schema has {}",
                schema.width()
            )));
        }
        let (b, n) = (model.symbols.sym("batch"), model.symbols.sym("nodes"));
        let width = schema.width() as i64;
        let typed = model
            .with_input_fact(0, f32::fact(&[b.to_dim(), n.to_dim(), width.to_dim()]).into())
            .and_then(|m| m.with_input_fact(1, f32::fact(&[b.to_dim(), n.to_dim(), n.to_dim()]).into()))
            .and_then(|m| m.with_input_fact(2, f32::fact(&[b.to_dim(), n.to_dim()]).into()))
            .and_then(|m| m.into_typed())
            .and_then(|m| m.into_decluttered())
            .map_err(|e| bad(format!("does not take x [batch, nodes, {width}], adj, mask: {e}")))?;
        Ok(RobotModel { typed, batch: b, nodes: n, plans: Default::default(), robot: robot.to_string() })
    }

    /// The optimised plan for `b` graphs of `n` nodes, made on first use.
    fn plan(&self, b: usize, n: usize) -> TractResult<Plan> {
        let mut plans = self.plans.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(p) = plans.get(&(b, n)) {
            return Ok(p.clone());
        }
        let sizes = HashMap::from([
            (self.batch.clone(), (b as i64).to_dim()),
            (self.nodes.clone(), (n as i64).to_dim()),
        ]);
        let plan = self.typed.set_symbols(&sizes)?.into_optimized()?.into_runnable()?;
        plans.insert((b, n), plan.clone());
        Ok(plan)
    }

    /// `V_ap` in seconds for each padded graph: `x` [B, N, F], `adj` [B, N, N], `mask` [B, N].
    pub fn run(
        &self,
        b: usize,
        n: usize,
        x: &[f32],
        adj: &[f32],
        mask: &[f32],
    ) -> Result<Vec<f32>, CoreError> {
        let bad = |e: TractError| CoreError::Model {
            robot: self.robot.clone(),
            reason: format!("running it failed: {e}"),
        };
        let width = FeatureSchema::shipped().width();
        if b == 0 {
            return Ok(Vec::new());
        }
        if n == 0 {
            return Err(CoreError::Model {
                robot: self.robot.clone(),
                reason: "a graph without nodes".into(),
            });
        }
        let x = Tensor::from_shape(&[b, n, width], x).map_err(bad)?;
        let adj = Tensor::from_shape(&[b, n, n], adj).map_err(bad)?;
        let mask = Tensor::from_shape(&[b, n], mask).map_err(bad)?;
        let out =
            self.plan(b, n).and_then(|p| p.run(tvec!(x.into(), adj.into(), mask.into()))).map_err(bad)?;
        let v = out[0].to_plain_array_view::<f32>().map_err(bad)?;
        Ok(v.iter().copied().collect())
    }
}

/// `V_ap^r(s)` from each robot's learned model; the robots' models of one batch run on the
/// workers lent to it ([`Estimator::lend_workers`]), each on its own.
pub struct LearnedEstimator {
    world: World,
    models: HashMap<String, RobotModel>,
    workers: StepWorkers,
}

impl LearnedEstimator {
    /// The estimator with this program's models for every robot of `world`.
    pub fn shipped(world: &World) -> Result<LearnedEstimator, CoreError> {
        Self::from_models(world, &mut |robot| shipped_model(world.kind, robot).map(<[u8]>::to_vec))
    }

    /// The estimator with the model `model_bytes(robot)` gives for every robot of `world`
    /// (`None`: there is none, which is an error naming the robot).
    pub fn from_models(
        world: &World,
        model_bytes: &mut dyn FnMut(&str) -> Option<Vec<u8>>,
    ) -> Result<LearnedEstimator, CoreError> {
        Self::for_robots(world, &world.robot_ids(), model_bytes)
    }

    /// As [`LearnedEstimator::from_models`], for `robots` of `world` only: a session estimates
    /// only the robots present, and each model takes tens of milliseconds to load (hundreds
    /// in a browser's freshly compiled module).
    pub fn for_robots(
        world: &World,
        robots: &[String],
        model_bytes: &mut dyn FnMut(&str) -> Option<Vec<u8>>,
    ) -> Result<LearnedEstimator, CoreError> {
        let mut models = HashMap::new();
        for id in robots {
            world.robot(id)?;
            let bytes = model_bytes(id).ok_or_else(|| CoreError::Model {
                robot: id.clone(),
                reason: format!(
                    "not in this build and not given (it would be {})",
                    model_path(world.kind, id)
                ),
            })?;
            models.insert(id.clone(), RobotModel::from_bytes(world.kind, id, &bytes)?);
        }
        Ok(LearnedEstimator { world: world.clone(), models, workers: StepWorkers::default() })
    }
}

impl Estimator for LearnedEstimator {
    fn name(&self) -> &'static str {
        "learned"
    }

    /// One forward pass per robot for the whole batch: about a millisecond.
    fn screens_proposals(&self) -> bool {
        true
    }

    fn anticipatory_costs(
        &mut self,
        states: &[State],
        robots: &[String],
    ) -> Result<Vec<Vec<f64>>, CoreError> {
        let schema = FeatureSchema::shipped();
        let n = node_count_of(&self.world);
        let b = states.len();
        let mut x = Vec::with_capacity(b * n * schema.width());
        let mut adj = Vec::with_capacity(b * n * n);
        for s in states {
            let g = scene_graph(&self.world, s, schema)?;
            x.extend(g.feature_matrix());
            adj.extend(g.adjacency());
        }
        let mask = vec![1.0; b * n];
        let mut models = Vec::with_capacity(robots.len());
        for r in robots {
            let model = match self.models.get(r) {
                Some(m) => m,
                None => {
                    self.world.robot(r)?;
                    let mut loaded: Vec<&str> = self.models.keys().map(String::as_str).collect();
                    loaded.sort_unstable();
                    return Err(CoreError::Model {
                        robot: r.clone(),
                        reason: format!(
                            "not loaded: this estimator has the models of {} only",
                            loaded.join(", ")
                        ),
                    });
                }
            };
            models.push(model);
        }
        let per_robot = self
            .workers
            .map(&models, |model| model.run(b, n, &x, &adj, &mask))
            .into_iter()
            .collect::<Result<Vec<_>, CoreError>>()?;
        // The models answer in seconds; estimators speak in plan-cost units.
        Ok((0..b).map(|i| per_robot.iter().map(|v| tenths(f64::from(v[i]))).collect()).collect())
    }

    fn lend_workers(&mut self, workers: &StepWorkers) {
        self.workers = workers.clone();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "shipped-models")]
    #[test]
    fn an_estimator_for_some_robots_loads_theirs_and_names_the_others() {
        let world = World::generate(WorldKind::Restaurant, 1);
        let present = vec!["cook".to_string(), "server".to_string()];
        let bytes = &mut |r: &str| shipped_model(world.kind, r).map(<[u8]>::to_vec);
        let mut some = LearnedEstimator::for_robots(&world, &present, bytes).unwrap();
        let mut all = LearnedEstimator::shipped(&world).unwrap();
        let state = world.initial_state(&world.robot_ids()).unwrap();
        let states = std::slice::from_ref(&state);
        assert_eq!(
            some.anticipatory_costs(states, &present).unwrap(),
            all.anticipatory_costs(states, &present).unwrap()
        );
        let err = some.anticipatory_costs(states, &["cleaner".to_string()]).unwrap_err().to_string();
        assert!(err.contains("cleaner") && err.contains("has the models of cook, server only"), "{err}");
        let err = LearnedEstimator::for_robots(&world, &["waiter".to_string()], bytes).err().unwrap();
        assert!(err.to_string().contains("unknown robot `waiter`"), "{err}");
    }

    #[cfg(feature = "shipped-models")]
    #[test]
    fn models_run_on_lent_workers_answer_what_they_answer_one_after_another() {
        let world = World::generate(WorldKind::Restaurant, 2);
        let robots = world.robot_ids();
        let first = world.initial_state(&robots).unwrap();
        let states: Vec<State> = robots.iter().map(|r| world.with_acting(&first, r).unwrap()).collect();
        let mut serial = LearnedEstimator::shipped(&world).unwrap();
        let mut at_once = LearnedEstimator::shipped(&world).unwrap();
        at_once.lend_workers(&crate::workers::testing::backwards());
        let a = serial.anticipatory_costs(&states, &robots).unwrap();
        assert_eq!(a, at_once.anticipatory_costs(&states, &robots).unwrap());
        assert!(a.iter().all(|row| row.len() == robots.len()));
        let mut with_a_stranger = robots.clone();
        with_a_stranger.push("butler".into());
        let err = at_once.anticipatory_costs(&states, &with_a_stranger).unwrap_err().to_string();
        assert!(err.contains("unknown robot `butler`"), "{err}");
    }

    #[test]
    fn parity_scales_with_the_value_and_refuses_what_is_not_finite() {
        // CI's smoke model: 9 ULP apart at 149 s.
        assert!(within_parity(149.06865, 149.0686));
        assert!(!within_parity(149.1, 149.0686));
        assert!(within_parity(0.00005, 0.0));
        assert!(!within_parity(0.0002, 0.0));
        assert!(!within_parity(f32::NAN, 1.0));
        assert!(!within_parity(f32::INFINITY, f32::INFINITY));
    }
}
