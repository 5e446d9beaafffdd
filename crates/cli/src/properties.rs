//! `--properties FILE`: a run's figures as one flat JSON object, the form Downward Lab's parsers
//! copy into a run's `properties` and its `fetch` merges (experiments/lab/).
//!
//! Flat, because lab's reports tabulate one value per attribute; sums beside means, because a
//! lab report adds a sharded row's shards together and only sums add up. Names follow lab's
//! Fast Downward conventions where one exists (`coverage`, `cost`, `expansions`,
//! `search_time`, `total_time`, `error` = `success` or what went wrong).

use crate::load::Failure;
use courtesy_core::run::experiment::{SequenceRecord, Setting};
use courtesy_core::EstimatorKind;
use serde_json::{json, Map, Value};
use std::path::Path;

/// Writes `value` to `path`, replacing it whole (a reader never sees half a file).
pub fn write(path: &Path, value: &Value) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).expect("json") + "\n";
    let temporary = path.with_extension("properties.tmp");
    std::fs::write(&temporary, text)
        .and_then(|()| std::fs::rename(&temporary, path))
        .map_err(|e| Failure::input(format!("cannot write `{}`: {e}", path.display())))
}

/// The properties of a command that failed before it had figures: no coverage, and why.
pub fn of_failure(command: &str, failure: &Failure) -> Value {
    json!({
        "command": command, "coverage": 0, "error": "input-error",
        "error_message": failure.message.trim_end(), "exit_code": failure.code,
    })
}

/// A setting's sums over the sequences run, per arm.
pub struct RowTotals {
    /// The setting's name.
    pub name: String,
    /// Sequences summed.
    pub sequences: usize,
    /// Per arm, in the setting's order: its name and its sums.
    pub arms: Vec<(String, ArmTotals)>,
}

/// One arm's sums over a setting's sequences.
#[derive(Default, Clone, Copy)]
pub struct ArmTotals {
    /// Total cost, in seconds.
    pub total_cost: f64,
    /// Help calls.
    pub help_calls: usize,
    /// Failed tasks.
    pub failed_tasks: usize,
    /// Tasks planned.
    pub tasks: usize,
    /// Planning time, in seconds.
    pub planner_time: f64,
}

impl ArmTotals {
    /// Adds `other`'s sums to these.
    fn add(&mut self, other: &ArmTotals) {
        self.total_cost += other.total_cost;
        self.help_calls += other.help_calls;
        self.failed_tasks += other.failed_tasks;
        self.tasks += other.tasks;
        self.planner_time += other.planner_time;
    }
}

impl RowTotals {
    /// The sums of `records`, the sequences of `setting`.
    pub fn of(setting: &Setting, records: &[SequenceRecord]) -> RowTotals {
        let arms = setting
            .arms
            .iter()
            .map(|arm| {
                let mut t = ArmTotals::default();
                for r in records.iter().filter_map(|r| r.runs.get(arm.name())) {
                    t.total_cost += r.total_cost;
                    t.help_calls += r.help_calls;
                    t.failed_tasks += r.failed;
                    t.tasks += r.step_costs.len();
                    t.planner_time += r.step_ms.iter().sum::<f64>() / 1e3;
                }
                (arm.name().to_string(), t)
            })
            .collect();
        RowTotals { name: setting.name.clone(), sequences: records.len(), arms }
    }
}

/// `bench`'s properties: the run's settings, then `<row>.<policy>.<figure>` for every row and
/// policy, and `<policy>_<figure>` summed over the rows.
pub fn bench(
    world: &str,
    estimator: EstimatorKind,
    sampling: &str,
    seed: u64,
    shard: Option<&str>,
    wall_s: f64,
    rows: &[RowTotals],
) -> Value {
    let mut p = Map::new();
    let mut put = |k: String, v: Value| {
        p.insert(k, v);
    };
    put("command".into(), json!("bench"));
    put("world".into(), json!(world));
    put("estimator".into(), json!(estimator));
    put("sampling".into(), json!(sampling));
    put("seed".into(), json!(seed));
    put("shard".into(), json!(shard));
    put("coverage".into(), json!(1));
    put("error".into(), json!("success"));
    put("total_time".into(), json!(wall_s));
    put("rows".into(), json!(rows.iter().map(|r| &r.name).collect::<Vec<_>>()));
    put("sequences".into(), json!(rows.iter().map(|r| r.sequences).sum::<usize>()));
    let mut overall: Vec<(String, ArmTotals)> = Vec::new();
    for row in rows {
        put(format!("{}.sequences", row.name), json!(row.sequences));
        for (arm, t) in &row.arms {
            let key = |figure: &str| format!("{}.{arm}.{figure}", row.name);
            put(key("total_cost"), json!(t.total_cost));
            put(key("mean_total_cost"), json!(t.total_cost / row.sequences.max(1) as f64));
            put(key("help_calls"), json!(t.help_calls));
            put(key("failed_tasks"), json!(t.failed_tasks));
            put(key("tasks"), json!(t.tasks));
            put(key("planner_time"), json!(t.planner_time));
            match overall.iter_mut().find(|(name, _)| name == arm) {
                Some((_, sum)) => sum.add(t),
                None => overall.push((arm.clone(), *t)),
            }
        }
    }
    for (arm, t) in overall {
        put(format!("{arm}_total_cost"), json!(t.total_cost));
        put(format!("{arm}_help_calls"), json!(t.help_calls));
        put(format!("{arm}_failed_tasks"), json!(t.failed_tasks));
        put(format!("{arm}_tasks"), json!(t.tasks));
        put(format!("{arm}_planner_time"), json!(t.planner_time));
    }
    Value::Object(p)
}
