//! Sharded runs (`--shard K/N`, `--merge`), steps on several threads (`--step-threads`) and
//! Downward Lab's properties (`--properties`), end to end through the binary: the shards of a
//! run merge into the report the whole run writes, a step's searches run at once give the
//! results they give one after another, and every way a merge can go wrong is refused by file
//! and field.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_courtesy")).args(args).output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("courtesy-shards-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A small row: four sequences of four tasks, the learned estimator (quick).
const SETTING: [&str; 11] = [
    "bench",
    "--robots",
    "cook,server",
    "--sequences",
    "4",
    "--tasks-per-robot",
    "2",
    "--estimator",
    "learned",
    "--threads",
    "1",
];

fn bench(extra: &[&str]) -> (i32, String, String) {
    run(&[&SETTING[..], extra].concat())
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `v` without what differs between any two runs of the same sequences: times.
fn without_timings(v: &Value) -> Value {
    match v {
        Value::Object(map) => Value::Object(
            map.iter()
                .filter(|(k, _)| {
                    !(k.ends_with("_ms") || *k == "wall_s" || *k == "phases" || *k == "step_phases")
                })
                .map(|(k, v)| (k.clone(), without_timings(v)))
                .collect(),
        ),
        Value::Array(items) => Value::Array(items.iter().map(without_timings).collect()),
        other => other.clone(),
    }
}

/// The CSV without its two timing columns (the last two).
fn csv_without_timings(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().map(|l| l.rsplitn(3, ',').nth(2).unwrap().to_string()).collect()
}

/// The records of a results file, header first, without timings.
fn records(path: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().map(|l| without_timings(&serde_json::from_str(l).unwrap())).collect()
}

#[test]
fn three_shards_merge_into_the_report_of_the_whole_run() {
    let dir = temp_dir("merge");
    let path = |p: &str| dir.join(p).display().to_string();
    let (code, _, stderr) = bench(&["--out", &path("whole")]);
    assert_eq!(code, 0, "{stderr}");
    for k in 1..=3 {
        let (shard, out, props) = (format!("{k}/3"), path(&format!("s{k}")), path(&format!("s{k}.json")));
        let (code, stdout, stderr) = bench(&["--shard", &shard, "--out", &out, "--properties", &props]);
        assert_eq!(code, 0, "{stderr}");
        assert!(stdout.contains(&format!("shard {k}/3 of seeds 0..")), "{stdout}");
        let file = dir.join(format!("s{k}/restaurant-cook+server.shard-{k}-of-3.jsonl"));
        // Shard 1 holds seeds 0 and 3, shards 2 and 3 one seed each: a header and its records.
        assert_eq!(records(&file).len(), 1 + if k == 1 { 2 } else { 1 }, "{}", file.display());
    }
    // A folder named twice, once by another path, is one folder, not a doubled shard.
    let again = format!("{}/../s1", path("s3"));
    let (code, stdout, stderr) =
        bench(&["--merge", &path("s2"), &path("s1"), &path("s3"), &again, "--out", &path("merged")]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("4 sequences per row, seeds 0..4"), "{stdout}");
    let (whole, merged) = (dir.join("whole"), dir.join("merged"));
    assert_eq!(
        without_timings(&read_json(&whole.join("restaurant.json"))),
        without_timings(&read_json(&merged.join("restaurant.json")))
    );
    assert_eq!(
        csv_without_timings(&whole.join("restaurant.csv")),
        csv_without_timings(&merged.join("restaurant.csv"))
    );
    let plot = "restaurant-cook+server.svg";
    assert_eq!(std::fs::read(whole.join(plot)).unwrap(), std::fs::read(merged.join(plot)).unwrap());
    let results = "restaurant-cook+server.jsonl";
    assert_eq!(records(&whole.join(results)), records(&merged.join(results)));
    // The shards' properties add up to the whole run's sums, as a lab report adds them.
    let report = read_json(&merged.join("restaurant.json"));
    for policy in ["myopic", "selfish", "courteous"] {
        let key = format!("cook+server.{policy}.total_cost");
        let shards: f64 =
            (1..=3).map(|k| read_json(&dir.join(format!("s{k}.json")))[&key].as_f64().unwrap()).sum();
        let mean = report["configs"][0]["policies"][policy]["mean_total_cost"].as_f64().unwrap();
        assert!(
            (shards - 4.0 * mean).abs() < 1e-6 * shards.max(1.0),
            "{policy}: {shards} against 4 x {mean}"
        );
    }
    let p = read_json(&dir.join("s2.json"));
    assert_eq!(
        (p["coverage"].clone(), p["error"].clone(), p["shard"].clone()),
        (1.into(), "success".into(), "2/3".into())
    );
    assert_eq!(p["sequences"], 1);
    assert!(p["courteous_total_cost"].is_number() && p["total_time"].is_number(), "{p}");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_step_on_several_threads_plans_what_it_plans_on_one() {
    let dir = temp_dir("step-threads");
    let path = |p: &str| dir.join(p).display().to_string();
    let results = dir.join("one/restaurant-cook+server.jsonl");
    let (code, _, stderr) = bench(&["--out", &path("one")]);
    assert_eq!(code, 0, "{stderr}");
    let (code, _, stderr) = bench(&["--step-threads", "3", "--out", &path("three")]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(records(&results), records(&dir.join("three/restaurant-cook+server.jsonl")));
    // The oracle plans its tasks on the step's threads too.
    let oracle = |threads: &str, out: &str| {
        let args = ["bench", "--robots", "cook,cleaner", "--sequences", "1", "--tasks-per-robot", "2"];
        run(&[&args[..], &["--threads", "1", "--step-threads", threads, "--out", out]].concat())
    };
    for (threads, out) in [("1", path("oracle-one")), ("2", path("oracle-two"))] {
        let (code, _, stderr) = oracle(threads, &out);
        assert_eq!(code, 0, "{stderr}");
    }
    let file = "restaurant-cook+cleaner.jsonl";
    let (one, two) =
        (records(&dir.join("oracle-one").join(file)), records(&dir.join("oracle-two").join(file)));
    assert_eq!(one, two);
    assert!(one.len() == 2 && one[1]["runs"]["courteous"].is_object(), "{one:?}");
    let (code, _, stderr) = bench(&["--step-threads", "0", "--out", &path("none")]);
    assert_eq!(code, 1);
    assert!(stderr.contains("--step-threads") && stderr.contains("at least 1"), "{stderr}");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_merge_refuses_shards_that_do_not_make_one_run() {
    let dir = temp_dir("refuse");
    let path = |p: &str| dir.join(p).display().to_string();
    for k in 1..=2 {
        assert_eq!(bench(&["--shard", &format!("{k}/2"), "--out", &path(&format!("s{k}"))]).0, 0);
    }
    let refused = |args: &[&str], says: &str| {
        let (code, _, stderr) = bench(args);
        assert_eq!(code, 1, "{args:?}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    };
    refused(&["--merge", &path("s1"), "--out", &path("m")], "cook+server: shard 2/2 missing");
    // The same shard twice, from two folders.
    std::fs::create_dir_all(dir.join("twin")).unwrap();
    let file = "restaurant-cook+server.shard-1-of-2.jsonl";
    std::fs::copy(dir.join("s1").join(file), dir.join("twin").join(file)).unwrap();
    refused(
        &["--merge", &path("s1"), &path("s2"), &path("twin"), "--out", &path("m")],
        "shard 1/2 of cook+server is in two files",
    );
    // Shards of other settings: the field is named.
    let oracle: Vec<&str> = SETTING.iter().map(|a| if *a == "learned" { "oracle" } else { a }).collect();
    let (code, _, stderr) =
        run(&[&oracle[..], &["--merge", &path("s1"), &path("s2"), "--out", &path("m")]].concat());
    assert_eq!(code, 1);
    assert!(stderr.contains("its field `estimator` is \"learned\", this merge's is \"oracle\""), "{stderr}");
    // More sequences than the shards ran: the shard that lacks them is named.
    let longer: Vec<&str> = SETTING.iter().map(|a| if *a == "4" { "5" } else { a }).collect();
    let (code, _, stderr) =
        run(&[&longer[..], &["--merge", &path("s1"), &path("s2"), "--out", &path("m")]].concat());
    assert_eq!(code, 1);
    assert!(stderr.contains("(shard 1/2) lacks 1 of its sequences (seeds 4)"), "{stderr}");
    // Shards of two cuts.
    assert_eq!(bench(&["--shard", "2/3", "--out", &path("third")]).0, 0);
    refused(
        &["--merge", &path("s1"), &path("third"), "--out", &path("m")],
        "the shards of one run are cut into one N",
    );
    // A shard file that holds another shard's sequence: overlapping shards.
    std::fs::create_dir_all(dir.join("overlap")).unwrap();
    let second = std::fs::read_to_string(dir.join("s2/restaurant-cook+server.shard-2-of-2.jsonl")).unwrap();
    std::fs::write(
        dir.join("overlap").join(file),
        second.replacen(r#""shard":{"index":2"#, r#""shard":{"index":1"#, 1),
    )
    .unwrap();
    refused(
        &["--merge", &path("overlap"), &path("s2"), "--out", &path("m")],
        "which is shard 2/2's: overlapping shards",
    );
    refused(&["--merge", &path("nowhere"), "--out", &path("m")], "cannot read the folder");
    // Bad shards are refused before any work.
    for (shard, says) in [
        ("0/4", "from 1 to N = 4"),
        ("5/4", "so 5 is none"),
        ("1/0", "at least 1 shard"),
        ("x/2", "not a whole number"),
    ] {
        refused(&["--shard", shard, "--out", &path("m")], says);
    }
    refused(&["--shard", "5/5", "--out", &path("m")], "4 sequences give shard 5/5 none");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn datagen_shards_merge_into_the_file_the_whole_run_writes() {
    let dir = temp_dir("datagen");
    let path = |p: &str| dir.join(p).display().to_string();
    let setting = [
        "datagen",
        "--world",
        "restaurant",
        "--robot",
        "cleaner",
        "--states",
        "3",
        "--chunk",
        "1",
        "--threads",
        "1",
    ];
    let datagen = |extra: &[&str]| run(&[&setting[..], extra].concat());
    assert_eq!(datagen(&["--out", &path("whole.safetensors")]).0, 0);
    for k in 1..=2 {
        std::fs::create_dir_all(dir.join(format!("s{k}"))).unwrap();
        let (code, stdout, stderr) =
            datagen(&["--shard", &format!("{k}/2"), "--out", &path(&format!("s{k}/part.safetensors"))]);
        assert_eq!(code, 0, "{stderr}");
        assert!(stdout.contains(&format!("shard {k}/2: its {} of 3 chunks", 3 - k)), "{stdout}");
    }
    let parts = |k: usize| path(&format!("s{k}/part.safetensors.parts"));
    let (code, _, stderr) = datagen(&["--merge", &parts(1), "--out", &path("merged.safetensors")]);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("chunk 1 (`chunk-00001.safetensors`) is in none of the --merge folders"),
        "{stderr}"
    );
    let (code, _, stderr) = datagen(&["--merge", &parts(1), &parts(2), "--out", &path("merged.safetensors")]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        std::fs::read(dir.join("whole.safetensors")).unwrap(),
        std::fs::read(dir.join("merged.safetensors")).unwrap()
    );
    let other: Vec<&str> = setting.iter().map(|a| if *a == "cleaner" { "cook" } else { a }).collect();
    let (code, _, stderr) =
        run(&[&other[..], &["--merge", &parts(1), &parts(2), "--out", &path("m.safetensors")]].concat());
    assert_eq!(code, 1);
    assert!(stderr.contains("holds chunks of another run"), "{stderr}");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn plan_and_simulate_write_lab_properties_even_when_they_fail() {
    let dir = temp_dir("properties");
    let props = dir.join("properties.json");
    let p = props.to_str().unwrap();
    let fixture = |f: &str| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures").join(f).display().to_string()
    };
    let plan = |domain: &str, problem: &str| {
        run(&["plan", "--domain", &fixture(domain), "--problem", &fixture(problem), "--properties", p]).0
    };
    assert_eq!(plan("ok/domain.pddl", "ok/problem.pddl"), 0);
    let v = read_json(&props);
    assert_eq!(
        (v["coverage"].clone(), v["cost"].clone(), v["plan_length"].clone()),
        (1.into(), 9.into(), 5.into())
    );
    assert_eq!(v["error"], "success");
    for attribute in ["expansions", "generated", "evaluations", "search_time", "total_time"] {
        assert!(v[attribute].is_number(), "{attribute}: {v}");
    }
    assert_eq!(plan("unsolvable/domain.pddl", "unsolvable/problem.pddl"), 2);
    let v = read_json(&props);
    assert_eq!((v["coverage"].clone(), v["error"].clone()), (0.into(), "search-unsolvable".into()));
    assert!(v.get("cost").is_none(), "{v}");
    assert_eq!(plan("ok/domain.pddl", "broken/unclosed-paren.pddl"), 1);
    let v = read_json(&props);
    assert_eq!((v["coverage"].clone(), v["error"].clone()), (0.into(), "input-error".into()));
    assert!(v["error_message"].as_str().unwrap().contains("unclosed-paren.pddl"), "{v}");
    let (code, _, stderr) = run(&[
        "simulate",
        "--world",
        "restaurant",
        "--robots",
        "cleaner",
        "--tasks-per-robot",
        "2",
        "--sequences",
        "2",
        "--properties",
        p,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v = read_json(&props);
    assert_eq!(
        (v["command"].clone(), v["sequences"].clone(), v["tasks"].clone()),
        ("simulate".into(), 2.into(), 4.into())
    );
    assert!(v["total_cost"].as_f64().unwrap() > 0.0 && v["coverage"].is_number(), "{v}");
    std::fs::remove_dir_all(dir).ok();
}
