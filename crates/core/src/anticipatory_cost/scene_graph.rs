//! The scene graph of a world state: what a learned estimator of anticipatory cost sees.
//!
//! Nodes are the rooms, fixtures, objects and robots; each has a feature vector laid out by the
//! versioned [`FeatureSchema`] in `models/scene-graph.json` (read by the trainer too): its kind
//! and class one-hot, state flags, the foods it contains, which robots reach it, its position.
//! Edges, undirected: an object on a fixture or held by a robot, a fixture in its room, a robot
//! at a fixture, rooms joined by a door.

use crate::error::CoreError;
use crate::world::World;
use courtesy_planner::State;
use petgraph::graph::{NodeIndex, UnGraph};
use std::collections::HashMap;
use std::sync::OnceLock;

/// The schema the shipped models were trained with.
pub const SCHEMA_TEXT: &str = include_str!("../../../../models/scene-graph.json");

/// Metres per unit of the position features.
const POSITION_SCALE: f64 = 10.0;

/// Which features a node has, in order, and the schema's version.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureSchema {
    /// Bumped whenever `features` changes; models record it.
    pub version: u32,
    /// Feature names, in vector order.
    pub features: Vec<String>,
    index: HashMap<String, usize>,
}

impl FeatureSchema {
    /// Reads a schema (the JSON of `models/scene-graph.json`).
    pub fn parse(text: &str) -> Result<FeatureSchema, CoreError> {
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| CoreError::Schema(format!("not JSON: {e}")))?;
        let version = v["version"]
            .as_u64()
            .and_then(|n| u32::try_from(n).ok())
            .ok_or_else(|| CoreError::Schema("`version` must be a whole number".into()))?;
        let features: Vec<String> = v["features"]
            .as_array()
            .ok_or_else(|| CoreError::Schema("`features` must be a list of names".into()))?
            .iter()
            .map(|f| f.as_str().map(str::to_string))
            .collect::<Option<_>>()
            .ok_or_else(|| CoreError::Schema("every feature must be a name".into()))?;
        let mut index = HashMap::new();
        for (i, f) in features.iter().enumerate() {
            if index.insert(f.clone(), i).is_some() {
                return Err(CoreError::Schema(format!("feature `{f}` is listed twice")));
            }
        }
        for needed in ["kind:room", "kind:fixture", "kind:object", "kind:robot", "x", "y"] {
            if !index.contains_key(needed) {
                return Err(CoreError::Schema(format!("feature `{needed}` is missing")));
            }
        }
        Ok(FeatureSchema { version, features, index })
    }

    /// The schema of `models/scene-graph.json`, as built into this program.
    pub fn shipped() -> &'static FeatureSchema {
        static SHIPPED: OnceLock<FeatureSchema> = OnceLock::new();
        SHIPPED.get_or_init(|| {
            FeatureSchema::parse(SCHEMA_TEXT).expect("models/scene-graph.json is a valid schema")
        })
    }

    /// Features per node.
    pub fn width(&self) -> usize {
        self.features.len()
    }

    fn slot(&self, name: &str) -> Result<usize, CoreError> {
        self.index.get(name).copied().ok_or_else(|| {
            CoreError::Schema(format!("schema version {} has no feature `{name}`", self.version))
        })
    }
}

/// What a node stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeKind {
    /// A room.
    Room,
    /// A fixture (a location).
    Fixture,
    /// A movable object.
    Object,
    /// A robot.
    Robot,
}

/// How two nodes are related.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relation {
    /// An object on a fixture.
    On,
    /// A robot holding an object.
    Holding,
    /// A fixture in a room.
    InRoom,
    /// A robot at a fixture.
    At,
    /// Two rooms joined by a door.
    Door,
}

/// A node: its name, kind and features.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneNode {
    /// The PDDL name (rooms: the room's name).
    pub name: String,
    /// What it is.
    pub kind: NodeKind,
    /// Its feature vector, laid out by the schema.
    pub features: Vec<f32>,
}

/// A world state as a graph.
#[derive(Debug, Clone)]
pub struct SceneGraph {
    /// The graph.
    pub graph: UnGraph<SceneNode, Relation>,
}

impl SceneGraph {
    /// Nodes.
    pub fn node_count(&self) -> usize {
        self.graph.node_count()
    }

    /// The node features, row-major (`node_count` × schema width).
    pub fn feature_matrix(&self) -> Vec<f32> {
        self.graph.node_weights().flat_map(|n| n.features.iter().copied()).collect()
    }

    /// Each edge once, as (node, node) indices.
    pub fn edge_list(&self) -> Vec<(usize, usize)> {
        self.graph
            .edge_indices()
            .filter_map(|e| self.graph.edge_endpoints(e))
            .map(|(a, b)| (a.index(), b.index()))
            .collect()
    }

    /// The dense symmetric adjacency, row-major (`node_count`²), 1 where an edge joins two nodes.
    pub fn adjacency(&self) -> Vec<f32> {
        let n = self.node_count();
        let mut a = vec![0.0; n * n];
        for (i, j) in self.edge_list() {
            a[i * n + j] = 1.0;
            a[j * n + i] = 1.0;
        }
        a
    }
}

fn words(fact: &str) -> Vec<&str> {
    fact.trim_matches(|c| c == '(' || c == ')').split_whitespace().collect()
}

/// Rooms whose walls pass through the door's middle.
fn door_rooms(world: &World) -> Vec<(usize, usize)> {
    let rooms = &world.layout.rooms;
    let on_wall = |r: &crate::world::layout::Room, x: f64, y: f64| {
        let eps = 1e-6;
        let inside_x = x >= r.min.x - eps && x <= r.max.x + eps;
        let inside_y = y >= r.min.y - eps && y <= r.max.y + eps;
        let on_x = (x - r.min.x).abs() < eps || (x - r.max.x).abs() < eps;
        let on_y = (y - r.min.y).abs() < eps || (y - r.max.y).abs() < eps;
        inside_x && inside_y && (on_x || on_y)
    };
    let mut out = Vec::new();
    for d in &world.layout.doors {
        let (x, y) = ((d.a.x + d.b.x) / 2.0, (d.a.y + d.b.y) / 2.0);
        let touching: Vec<usize> = (0..rooms.len()).filter(|&i| on_wall(&rooms[i], x, y)).collect();
        for (k, &a) in touching.iter().enumerate() {
            for &b in &touching[k + 1..] {
                out.push((a, b));
            }
        }
    }
    out
}

/// The scene graph of `state` in `world`, its features laid out by `schema`. A class or state
/// the schema has no feature for is an error naming it (the schema is older than the world).
pub fn scene_graph(world: &World, state: &State, schema: &FeatureSchema) -> Result<SceneGraph, CoreError> {
    let facts = world.describe(state)?;
    let parsed: Vec<Vec<&str>> = facts.iter().map(|f| words(f)).collect();
    let holds = |pred: &str, args: &[&str]| parsed.iter().any(|p| p[0] == pred && p[1..] == *args);
    let width = schema.width();
    let (fx, fy) = (schema.slot("x")?, schema.slot("y")?);
    let mut graph: UnGraph<SceneNode, Relation> = UnGraph::new_undirected();
    let new_node =
        |kind: NodeKind, name: &str, class: String, x: f64, y: f64| -> Result<SceneNode, CoreError> {
            let mut features = vec![0.0f32; width];
            let kind_name = match kind {
                NodeKind::Room => "kind:room",
                NodeKind::Fixture => "kind:fixture",
                NodeKind::Object => "kind:object",
                NodeKind::Robot => "kind:robot",
            };
            features[schema.slot(kind_name)?] = 1.0;
            features[schema.slot(&class)?] = 1.0;
            features[fx] = (x / POSITION_SCALE) as f32;
            features[fy] = (y / POSITION_SCALE) as f32;
            Ok(SceneNode { name: name.to_string(), kind, features })
        };
    let set = |n: &mut SceneNode, feature: &str| -> Result<(), CoreError> {
        n.features[schema.slot(feature)?] = 1.0;
        Ok(())
    };

    let mut rooms = Vec::new();
    for r in &world.layout.rooms {
        let node = new_node(
            NodeKind::Room,
            &r.name,
            format!("room:{}", r.name),
            (r.min.x + r.max.x) / 2.0,
            (r.min.y + r.max.y) / 2.0,
        )?;
        rooms.push(graph.add_node(node));
    }
    for (a, b) in door_rooms(world) {
        graph.add_edge(rooms[a], rooms[b], Relation::Door);
    }

    let reach_of = |fixture: &str| -> Vec<usize> {
        world
            .robots
            .iter()
            .enumerate()
            .filter(|(_, r)| r.reach.iter().any(|f| f == fixture))
            .map(|(i, _)| i)
            .collect()
    };
    let mut fixtures: HashMap<&str, (NodeIndex, (f64, f64))> = HashMap::new();
    for f in &world.layout.fixtures {
        let mut node =
            new_node(NodeKind::Fixture, &f.name, format!("fixture:{}", f.class), f.pos.x, f.pos.y)?;
        if f.high {
            set(&mut node, "high")?;
        }
        if world.statics.iter().any(|s| s.predicate == "openable" && s.args == [f.name.clone()]) {
            set(&mut node, "openable")?;
        }
        if holds("open", &[&f.name]) {
            set(&mut node, "open")?;
        }
        for i in reach_of(&f.name) {
            set(&mut node, &format!("reach:{i}"))?;
        }
        let id = graph.add_node(node);
        if let Some(&room) = rooms.get(f.room) {
            graph.add_edge(id, room, Relation::InRoom);
        }
        fixtures.insert(f.name.as_str(), (id, (f.pos.x, f.pos.y)));
    }

    let mut robots: HashMap<&str, (NodeIndex, (f64, f64))> = HashMap::new();
    for (i, r) in world.robots.iter().enumerate() {
        let at = parsed
            .iter()
            .find(|p| p[0] == "robot-at" && p.get(1) == Some(&r.id.as_str()))
            .and_then(|p| p.get(2).copied());
        let spot = at.and_then(|a| fixtures.get(a));
        let (x, y) = spot.map_or((0.0, 0.0), |s| s.1);
        let mut node = new_node(NodeKind::Robot, &r.id, format!("robot:{}", r.id), x, y)?;
        set(&mut node, &format!("reach:{i}"))?;
        if holds("present", &[&r.id]) {
            set(&mut node, "present")?;
        }
        if holds("hand-free", &[&r.id]) {
            set(&mut node, "hand-free")?;
        }
        let id = graph.add_node(node);
        if let Some(&(f, _)) = spot {
            graph.add_edge(id, f, Relation::At);
        }
        robots.insert(r.id.as_str(), (id, (x, y)));
    }

    for o in &world.objects {
        let on = parsed
            .iter()
            .find(|p| p[0] == "at" && p.get(1) == Some(&o.name.as_str()))
            .and_then(|p| p.get(2).copied());
        let holder = parsed
            .iter()
            .find(|p| p[0] == "holding" && p.get(2) == Some(&o.name.as_str()))
            .and_then(|p| p.get(1).copied());
        let (x, y) = on
            .and_then(|f| fixtures.get(f))
            .or_else(|| holder.and_then(|r| robots.get(r)))
            .map_or((0.0, 0.0), |s| s.1);
        let mut node = new_node(NodeKind::Object, &o.name, format!("object:{}", o.class), x, y)?;
        for flag in ["dirty", "cooked", "empty"] {
            if holds(flag, &[&o.name]) {
                set(&mut node, flag)?;
            }
        }
        for p in parsed.iter().filter(|p| p[0] == "contains" && p.get(1) == Some(&o.name.as_str())) {
            set(&mut node, &format!("contains:{}", p[2]))?;
        }
        for s in world.statics.iter().filter(|s| s.predicate == "box-of" && s.args.first() == Some(&o.name)) {
            set(&mut node, &format!("box-of:{}", s.args[1]))?;
        }
        if let Some(f) = on {
            for i in reach_of(f) {
                set(&mut node, &format!("reach:{i}"))?;
            }
        }
        if let Some(r) = holder {
            set(&mut node, "held")?;
            if let Some(i) = world.robots.iter().position(|x| x.id == r) {
                set(&mut node, &format!("reach:{i}"))?;
            }
        }
        let id = graph.add_node(node);
        if let Some(&(f, _)) = on.and_then(|f| fixtures.get(f)) {
            graph.add_edge(id, f, Relation::On);
        }
        if let Some(&(r, _)) = holder.and_then(|r| robots.get(r)) {
            graph.add_edge(id, r, Relation::Holding);
        }
    }
    Ok(SceneGraph { graph })
}

/// How many nodes every scene graph of `world` has (one per room, fixture, object, robot).
pub fn node_count_of(world: &World) -> usize {
    world.layout.rooms.len() + world.layout.fixtures.len() + world.objects.len() + world.robots.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::WorldKind;

    fn feature(g: &SceneGraph, node: &str, name: &str) -> f32 {
        let s = FeatureSchema::shipped();
        let n = g.graph.node_weights().find(|n| n.name == node).unwrap_or_else(|| panic!("no node {node}"));
        n.features[s.slot(name).unwrap()]
    }

    fn neighbours(g: &SceneGraph, node: &str) -> Vec<String> {
        let i = g.graph.node_indices().find(|&i| g.graph[i].name == node).unwrap();
        let mut v: Vec<String> = g.graph.neighbors(i).map(|j| g.graph[j].name.clone()).collect();
        v.sort();
        v
    }

    #[test]
    fn the_restaurant_graph_has_every_entity_its_states_and_relations() {
        let world = World::generate(WorldKind::Restaurant, 1);
        let present = vec!["cook".to_string(), "server".to_string()];
        let state = world.initial_state(&present).unwrap();
        let g = scene_graph(&world, &state, FeatureSchema::shipped()).unwrap();
        assert_eq!(g.node_count(), node_count_of(&world));
        // Seed 1 (see `courtesy world --kind restaurant --seed 1 --task make-oats --robot cook
        // --export DIR`): mug2 dirty on the counter, pan3 on the high shelf, the cook at the
        // rack; the cleaner is not present.
        assert_eq!(feature(&g, "mug2", "dirty"), 1.0);
        assert_eq!(feature(&g, "mug1", "dirty"), 0.0);
        assert_eq!(feature(&g, "high-shelf", "high"), 1.0);
        assert_eq!(feature(&g, "cook", "present"), 1.0);
        assert_eq!(feature(&g, "cleaner", "present"), 0.0);
        assert_eq!(feature(&g, "stove", "reach:0"), 1.0, "the cook reaches the stove");
        assert_eq!(feature(&g, "stove", "reach:1"), 0.0, "the server does not");
        assert_eq!(feature(&g, "pasta-box1", "box-of:pasta"), 1.0);
        assert!(neighbours(&g, "high-shelf").contains(&"pan3".to_string()));
        assert!(neighbours(&g, "counter").contains(&"mug2".to_string()));
        assert!(neighbours(&g, "stove").contains(&"kitchen".to_string()));
        assert_eq!(neighbours(&g, "cook"), vec!["rack".to_string()]);
        assert_eq!(neighbours(&g, "kitchen").iter().filter(|n| *n == "dining-room").count(), 1);
        let a = g.adjacency();
        let n = g.node_count();
        assert!((0..n).all(|i| a[i * n + i] == 0.0 && (0..n).all(|j| a[i * n + j] == a[j * n + i])));
        assert_eq!(g.feature_matrix().len(), n * FeatureSchema::shipped().width());
    }

    #[test]
    fn a_held_object_hangs_off_its_robot_and_the_home_has_openable_fixtures() {
        let world = World::generate(WorldKind::Restaurant, 1);
        let g = world.grounded().unwrap();
        let state = world.initial_state(&world.robot_ids()).unwrap();
        let ops = &g.task().operators;
        let op = |name: &str| ops.iter().find(|o| o.name == name).unwrap_or_else(|| panic!("no {name}"));
        // The cook starts at the fridge; pan1 is on the rack.
        let acting = op("(move cook fridge rack)").apply(&world.with_acting(&state, "cook").unwrap());
        let pick = op("(pick cook pan1 rack)");
        assert!(pick.applicable(&acting));
        let object = pick.name.split_whitespace().nth(2).unwrap().to_string();
        let sg = scene_graph(&world, &pick.apply(&acting), FeatureSchema::shipped()).unwrap();
        assert_eq!(feature(&sg, &object, "held"), 1.0);
        assert_eq!(feature(&sg, "cook", "hand-free"), 0.0);
        assert_eq!(neighbours(&sg, &object), vec!["cook".to_string()]);

        let home = World::generate(WorldKind::Home, 2);
        let sg =
            scene_graph(&home, &home.initial_state(&home.robot_ids()).unwrap(), FeatureSchema::shipped())
                .unwrap();
        assert_eq!(feature(&sg, "fridge", "openable"), 1.0);
        assert_eq!(feature(&sg, "sofa", "openable"), 0.0);
        assert_eq!(sg.node_count(), node_count_of(&home));
    }

    #[test]
    fn a_schema_without_a_feature_the_world_needs_is_refused_by_name() {
        let text = SCHEMA_TEXT.replace("\"fixture:stove\", ", "");
        let schema = FeatureSchema::parse(&text).unwrap();
        let world = World::generate(WorldKind::Restaurant, 1);
        let state = world.initial_state(&world.robot_ids()).unwrap();
        let err = scene_graph(&world, &state, &schema).unwrap_err().to_string();
        assert!(err.contains("no feature `fixture:stove`"), "{err}");
        assert!(FeatureSchema::parse("{\"version\": 1, \"features\": [\"x\", \"x\"]}").is_err());
        assert!(FeatureSchema::parse("not json").unwrap_err().to_string().contains("not JSON"));
    }
}
