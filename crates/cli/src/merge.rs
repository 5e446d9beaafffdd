//! `courtesy bench --merge DIR...`: the shards of a run joined into the records an unsharded run
//! of the same settings would have, so the report made from them is that run's report.
//!
//! A merge trusts nothing it has not checked: every shard file must be of the settings asked
//! for (the field that differs is named), the shards must be one cut (one N, each K once), each
//! shard must hold exactly its own sequences (none of another's: overlapping shards) and all of
//! them (an unfinished shard is named, with what it lacks).

use crate::load::Failure;
use crate::results_file::{differences, read_file, Header};
use crate::shard::Shard;
use courtesy_core::run::experiment::SequenceRecord;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One shard's file and its records in the merged range.
struct ShardFile {
    path: PathBuf,
    shard: Shard,
    records: Vec<SequenceRecord>,
}

/// The records of `seeds` of the setting whose unsharded results file is named `stem.jsonl`,
/// gathered from the shard files `stem.shard-K-of-N.jsonl` in `dirs`, checked against `wanted`
/// (the header of an unsharded run of the settings asked for).
pub fn merged_records(
    dirs: &[PathBuf],
    stem: &str,
    wanted: &Header,
    seeds: std::ops::Range<u64>,
) -> Result<Vec<SequenceRecord>, Failure> {
    let mut by_index: BTreeMap<usize, ShardFile> = BTreeMap::new();
    for path in shard_files(dirs, stem)? {
        let file = read_shard(&path, wanted, &seeds)?;
        if let Some(first) = by_index.values().next() {
            if first.shard.count != file.shard.count {
                return Err(Failure::input(format!(
                    "`{}` is shard {} but `{}` is shard {}: the shards of one run are cut into one N",
                    first.path.display(),
                    first.shard,
                    path.display(),
                    file.shard
                )));
            }
        }
        if let Some(twin) = by_index.get(&file.shard.index) {
            return Err(Failure::input(format!(
                "shard {} of {} is in two files, `{}` and `{}`: merge each shard once",
                file.shard,
                wanted.config,
                twin.path.display(),
                path.display()
            )));
        }
        by_index.insert(file.shard.index, file);
    }
    let looked = || dirs.iter().map(|d| format!("`{}`", d.display())).collect::<Vec<_>>().join(", ");
    let Some(count) = by_index.values().next().map(|f| f.shard.count) else {
        return Err(Failure::input(format!(
            "no shard of {} (files `{stem}.shard-K-of-N.jsonl`) in {}",
            wanted.config,
            looked()
        )));
    };
    let missing: Vec<String> =
        (1..=count).filter(|k| !by_index.contains_key(k)).map(|k| format!("{k}/{count}")).collect();
    if !missing.is_empty() {
        return Err(Failure::input(format!(
            "{}: shard {} missing (looked in {})",
            wanted.config,
            missing.join(", "),
            looked()
        )));
    }
    let mut records: Vec<SequenceRecord> = by_index.into_values().flat_map(|f| f.records).collect();
    records.sort_by_key(|r| r.seed);
    Ok(records)
}

/// The shard files of `stem` in `dirs`, in a stable order. A folder named twice (`--merge s1
/// s1`, or `s1` and `./s1`) is read once: it is one folder, not two copies of its shards.
fn shard_files(dirs: &[PathBuf], stem: &str) -> Result<Vec<PathBuf>, Failure> {
    let prefix = format!("{stem}.shard-");
    let mut seen = Vec::new();
    let mut found = Vec::new();
    for dir in dirs {
        let same = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.clone());
        if seen.contains(&same) {
            continue;
        }
        seen.push(same);
        let entries = std::fs::read_dir(dir).map_err(|e| {
            Failure::input(format!("--merge `{}`: cannot read the folder: {e}", dir.display()))
        })?;
        for entry in entries {
            let entry = entry.map_err(|e| Failure::input(format!("--merge `{}`: {e}", dir.display())))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with(&prefix) && name.ends_with(".jsonl") {
                found.push(entry.path());
            }
        }
    }
    found.sort();
    Ok(found)
}

/// One shard file, checked: its settings are `wanted`'s, and it holds exactly its shard's
/// sequences among `seeds`.
fn read_shard(path: &Path, wanted: &Header, seeds: &std::ops::Range<u64>) -> Result<ShardFile, Failure> {
    let Some((header, records)) = read_file(path)? else {
        return Err(Failure::input(format!("`{}` is empty: its shard never started", path.display())));
    };
    let Some(shard) = header.shard else {
        return Err(Failure::input(format!(
            "`{}` has no `shard` field: it is not a shard's results",
            path.display()
        )));
    };
    let differ = differences(&Header { shard: None, ..header.clone() }, wanted);
    if let Some((field, theirs, ours)) = differ.first() {
        return Err(Failure::input(format!(
            "`{}` (shard {shard}) is of other settings: its field `{field}` is {theirs}, this merge's is {ours}{}",
            path.display(),
            if differ.len() > 1 { format!(" ({} fields differ)", differ.len()) } else { String::new() }
        )));
    }
    let mut records: Vec<SequenceRecord> = records.into_iter().filter(|r| seeds.contains(&r.seed)).collect();
    records.sort_by_key(|r| r.seed);
    records.dedup_by_key(|r| r.seed);
    if let Some(stray) = records.iter().find(|r| !shard.holds(r.seed - seeds.start)) {
        return Err(Failure::input(format!(
            "`{}` (shard {shard}) holds the sequence of seed {}, which is shard {}'s: overlapping shards",
            path.display(),
            stray.seed,
            Shard::of(stray.seed - seeds.start, shard.count)
        )));
    }
    let lacking: Vec<u64> = seeds
        .clone()
        .filter(|&s| shard.holds(s - seeds.start))
        .filter(|s| records.binary_search_by_key(s, |r| r.seed).is_err())
        .collect();
    if !lacking.is_empty() {
        let shown: Vec<String> = lacking.iter().take(8).map(|s| s.to_string()).collect();
        return Err(Failure::input(format!(
            "`{}` (shard {shard}) lacks {} of its sequences (seeds {}{}): run that shard again, it resumes",
            path.display(),
            lacking.len(),
            shown.join(", "),
            if lacking.len() > shown.len() { ", ..." } else { "" }
        )));
    }
    Ok(ShardFile { path: path.to_path_buf(), shard, records })
}
