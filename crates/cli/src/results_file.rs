//! The resumable results file of `courtesy bench`: a header line with the settings, then one
//! JSON line per finished sequence, appended as soon as it finishes, so an interrupted run
//! resumes where it stopped and a longer run reuses a shorter one's sequences.

use crate::load::Failure;
use crate::shard::Shard;
use courtesy_core::focused_sampling::{ImaginedScreen, ProxyExpansions};
use courtesy_core::run::experiment::SequenceRecord;
use courtesy_core::EstimatorKind;
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{BufRead, Write as _};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The first line of a results file: the settings its sequences were run with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// The world kind's name.
    pub world: String,
    /// The setting's name.
    pub config: String,
    /// The robots present.
    pub present: Vec<String>,
    /// The robots tasked.
    pub tasked: Vec<String>,
    /// The arms' names.
    pub runs: Vec<String>,
    /// Tasks per tasked robot.
    pub tasks_per_robot: usize,
    /// The first sequence's seed.
    pub seed: u64,
    /// The estimator.
    pub estimator: EstimatorKind,
    /// Focused sampling's most proxies per step.
    pub max_proxies: usize,
    /// Absent from results files written before the option existed, which used 4.
    #[serde(default = "default_placements")]
    pub placements_per_object: usize,
    /// The proactive helper's iterations (0 without a helper).
    pub anneal_iterations: usize,
    /// Whether the learned estimator screened focused sampling's proposals (`--screen`);
    /// absent from results files written before the option existed, which did not.
    #[serde(default)]
    pub screen: bool,
    /// Imagined sampling's pool and planned proposals (`--imagine`); absent from results files
    /// written without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub imagine: Option<ImaginedScreen>,
    /// The proxies' expansion caps (`--proxy-expansions`); absent from results files written
    /// with the default caps, or before the option existed.
    #[serde(default, skip_serializing_if = "is_default")]
    pub proxy_expansions: ProxyExpansions,
    /// The shard of the sequences this file holds (`--shard`); absent when it holds them all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
}

fn default_placements() -> usize {
    4
}

fn is_default(caps: &ProxyExpansions) -> bool {
    *caps == ProxyExpansions::default()
}

/// An open results file: its finished sequences, and where new ones are appended.
pub struct ResultsFile {
    path: PathBuf,
    file: Mutex<File>,
    /// Every finished sequence in the file, by seed, including those outside this run's range.
    pub done: Vec<SequenceRecord>,
}

impl ResultsFile {
    /// Opens `path` for `header`, keeping the finished sequences of an earlier run of the same
    /// settings (unless `fresh`), and rewrites it without incomplete lines, atomically.
    pub fn open(path: &Path, header: &Header, fresh: bool) -> Result<ResultsFile, Failure> {
        let mut done = read(path, header, fresh)?;
        done.sort_by_key(|r| r.seed);
        done.dedup_by_key(|r| r.seed);
        let write_err = |e: std::io::Error| Failure::input(format!("cannot write `{}`: {e}", path.display()));
        let temporary = path.with_extension("jsonl.tmp");
        {
            let mut out = File::create(&temporary).map_err(write_err)?;
            writeln!(out, "{}", serde_json::to_string(header).expect("json")).map_err(write_err)?;
            for r in &done {
                writeln!(out, "{}", serde_json::to_string(r).expect("json")).map_err(write_err)?;
            }
            out.sync_all().map_err(write_err)?;
        }
        std::fs::rename(&temporary, path).map_err(write_err)?;
        let file = std::fs::OpenOptions::new().append(true).open(path).map_err(write_err)?;
        Ok(ResultsFile { path: path.to_path_buf(), file: Mutex::new(file), done })
    }

    /// Appends a finished sequence (from any thread).
    pub fn append(&self, record: &SequenceRecord) -> Result<(), Failure> {
        let line = serde_json::to_string(record).expect("json");
        let mut f = self.file.lock().expect("results file lock");
        writeln!(f, "{line}")
            .and_then(|_| f.flush())
            .map_err(|e| Failure::input(format!("cannot write `{}`: {e}", self.path.display())))
    }
}

/// The records already on disk for these settings.
fn read(path: &Path, header: &Header, fresh: bool) -> Result<Vec<SequenceRecord>, Failure> {
    if fresh || !path.exists() {
        return Ok(Vec::new());
    }
    let Some((found, records)) = read_file(path)? else { return Ok(Vec::new()) };
    if &found != header {
        return Err(Failure::input(format!(
            "`{}` holds results for other settings ({}); pass --fresh to discard them or --out to use another directory",
            path.display(),
            serde_json::to_string(&found).expect("json")
        )));
    }
    Ok(records)
}

/// A results file's header and its complete records (those with every arm of the header), or
/// nothing for an empty file.
pub fn read_file(path: &Path) -> Result<Option<(Header, Vec<SequenceRecord>)>, Failure> {
    let file =
        File::open(path).map_err(|e| Failure::input(format!("cannot read `{}`: {e}", path.display())))?;
    let mut lines = std::io::BufReader::new(file).lines();
    let first = match lines.next() {
        Some(line) => line.map_err(|e| Failure::input(format!("cannot read `{}`: {e}", path.display())))?,
        None => return Ok(None),
    };
    let found: Header = serde_json::from_str(&first).map_err(|e| {
        Failure::input(format!(
            "`{}` line 1 is not a results header ({e}); delete it or pass --fresh",
            path.display()
        ))
    })?;
    let mut records = Vec::new();
    for (i, line) in lines.enumerate() {
        let line = line.map_err(|e| Failure::input(format!("cannot read `{}`: {e}", path.display())))?;
        // A line cut short by an interrupted run, or missing an arm, is simply run again.
        match serde_json::from_str::<SequenceRecord>(&line) {
            Ok(r) if found.runs.iter().all(|name| r.runs.contains_key(name)) => records.push(r),
            _ if line.trim().is_empty() => {}
            _ => eprintln!("{}: line {} is incomplete; that sequence runs again", path.display(), i + 2),
        }
    }
    Ok(Some((found, records)))
}

/// The fields in which two headers differ, each with its two values: what a refused merge names.
pub fn differences(found: &Header, wanted: &Header) -> Vec<(String, String, String)> {
    let (serde_json::Value::Object(a), serde_json::Value::Object(b)) =
        (serde_json::to_value(found).expect("json"), serde_json::to_value(wanted).expect("json"))
    else {
        unreachable!("a header is a JSON object")
    };
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    let shown = |v: Option<&serde_json::Value>| v.map_or("absent".to_string(), |v| v.to_string());
    keys.into_iter()
        .filter(|k| a.get(*k) != b.get(*k))
        .map(|k| (k.clone(), shown(a.get(k)), shown(b.get(k))))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use courtesy_core::run::experiment::ArmRecord;

    #[test]
    fn a_record_read_back_holds_the_very_doubles_written() {
        // 18.3 + 7.1 + 11.7 + 4.1 in doubles: serde_json's default parser reads its shortest
        // text back as 41.2, one ulp off, and a merged report would then differ from the run's.
        let total = [18.3, 7.1, 11.7, 4.1].iter().sum::<f64>();
        assert_ne!(total, 41.2);
        let arm = ArmRecord {
            total_cost: total,
            help_calls: 0,
            failed: 0,
            unsolvable: 0,
            zero_cost: 0,
            step_costs: vec![total],
            step_ms: vec![0.1],
            step_phases: Vec::new(),
            helper_cost: 0.0,
        };
        let record = SequenceRecord { seed: 7, runs: [("courteous".to_string(), arm)].into() };
        let back: SequenceRecord = serde_json::from_str(&serde_json::to_string(&record).unwrap()).unwrap();
        assert_eq!(back.runs["courteous"].total_cost.to_bits(), total.to_bits());
        assert_eq!(back, record);
    }
}
