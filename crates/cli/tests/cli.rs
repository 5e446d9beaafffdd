//! The `courtesy` binary end to end: outputs, JSON fields and exit codes on real files.

use serde_json::json;
use std::path::PathBuf;
use std::process::Command;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures")
}

fn ipc(rel: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/ipc").join(rel).display().to_string()
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_courtesy")).args(args).output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn kitchen() -> (String, String) {
    let f = fixtures();
    (f.join("ok/domain.pddl").display().to_string(), f.join("ok/problem.pddl").display().to_string())
}

#[test]
fn plan_prints_an_ipc_plan_and_writes_it() {
    let (d, p) = kitchen();
    let out = std::env::temp_dir().join(format!("courtesy-cli-{}.plan", std::process::id()));
    let (code, stdout, _) = run(&["plan", "--domain", &d, "--problem", &p, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.contains("(wash mug1)\n") && stdout.contains("; cost = 9 (general cost)"), "{stdout}");
    let (code, stdout, _) =
        run(&["validate", "--domain", &d, "--problem", &p, "--plan", out.to_str().unwrap()]);
    assert_eq!((code, stdout.as_str()), (0, "valid: 5 step(s), cost 9\n"));
    std::fs::remove_file(out).ok();
}

#[test]
fn plan_json_has_the_documented_fields() {
    let (d, p) = kitchen();
    let (code, stdout, _) = run(&["plan", "--domain", &d, "--problem", &p, "--json", "--heuristic", "max"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["solved"], true);
    assert_eq!(v["cost"], 9);
    assert_eq!(v["plan"][0], "(pick mug1 counter)");
    for key in ["expanded", "generated", "parse_ms", "ground_ms", "search_ms"] {
        assert!(v[key].is_number(), "{key} missing in {stdout}");
    }
}

#[test]
fn a_pddl_error_exits_1_with_its_location() {
    let broken = fixtures().join("broken/undeclared-predicate.pddl").display().to_string();
    let (_, p) = kitchen();
    let (code, _, stderr) = run(&["plan", "--domain", &broken, "--problem", &p]);
    assert_eq!(code, 1);
    assert!(stderr.contains("undeclared-predicate.pddl:6:56") && stderr.contains("^^^^^^^^"), "{stderr}");
    let (code, stdout, _) = run(&["plan", "--domain", &broken, "--problem", &p, "--json"]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!((v["error"]["line"].as_u64(), v["error"]["column"].as_u64()), (Some(6), Some(56)));
}

#[test]
fn a_missing_file_exits_1_naming_it() {
    let (code, _, stderr) = run(&["plan", "--domain", "/nonexistent/d.pddl", "--problem", "x"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("/nonexistent/d.pddl"), "{stderr}");
}

#[test]
fn an_unsolvable_task_exits_2() {
    let f = fixtures();
    let d = f.join("unsolvable/domain.pddl");
    let p = f.join("unsolvable/problem.pddl");
    let (code, stdout, _) =
        run(&["plan", "--domain", d.to_str().unwrap(), "--problem", p.to_str().unwrap(), "--json"]);
    assert_eq!(code, 2, "{stdout}");
    assert!(stdout.contains("\"unsolvable\""));
}

#[test]
fn a_limit_exits_3() {
    let args =
        ["plan", "--domain", &ipc("blocks/domain.pddl"), "--problem", &ipc("blocks/probBLOCKS-9-0.pddl")];
    let (code, stdout, _) = run(&[&args[..], &["--heuristic", "blind", "--max-expansions", "10"]].concat());
    assert_eq!(code, 3, "{stdout}");
    assert!(stdout.contains("expansion limit"), "{stdout}");
}

#[test]
fn an_invalid_plan_exits_4_naming_the_step() {
    let (d, p) = kitchen();
    let plan = fixtures().join("plans/precondition.plan").display().to_string();
    let (code, stdout, _) = run(&["validate", "--domain", &d, "--problem", &p, "--plan", &plan, "--json"]);
    assert_eq!(code, 4);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["valid"], false);
    assert_eq!(v["error"]["step"], 3);
}

#[test]
fn a_bad_option_value_is_refused() {
    let (d, p) = kitchen();
    let (code, _, stderr) = run(&["plan", "--domain", &d, "--problem", &p, "--heuristic", "magic"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("unknown heuristic `magic`"), "{stderr}");
    for bad in ["0", "-1", "nan", "inf", "1e9"] {
        let (code, _, stderr) =
            run(&["plan", "--domain", &d, "--problem", &p, &format!("--time-limit={bad}")]);
        assert_eq!(code, 1, "{bad}: {stderr}");
        assert!(stderr.contains("is not a number of seconds above 0 and below 1e9"), "{stderr}");
    }
    let parity = fixtures().join("../../models/restaurant/cook.parity.json").display().to_string();
    for (option, bad) in [("--throughput", "100000"), ("--throughput", "0"), ("--seconds", "inf")] {
        let args = ["model", "--world", "restaurant", "--robot", "cook", "--parity", &parity, option, bad];
        let (code, _, stderr) = run(&args);
        assert_eq!(code, 1, "{option} {bad}: {stderr}");
    }
}

#[test]
fn world_exports_pddl_that_plans() {
    let dir = std::env::temp_dir().join(format!("courtesy-export-{}", std::process::id()));
    let d = dir.display().to_string();
    let (code, stdout, stderr) = run(&[
        "world",
        "--kind",
        "restaurant",
        "--seed",
        "7",
        "--task",
        "serve-food",
        "--arg",
        "table1",
        "--robot",
        "server",
        "--export",
        &d,
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let (domain, problem) = (dir.join("domain.pddl"), dir.join("problem.pddl"));
    let (code, stdout, _) = run(&[
        "plan",
        "--domain",
        domain.to_str().unwrap(),
        "--problem",
        problem.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{stdout}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(v["plan"]
        .as_array()
        .unwrap()
        .iter()
        .all(|s| s.as_str().unwrap().contains("server") || s.as_str().unwrap().starts_with("(help-")));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn world_svg_and_unknown_names() {
    let svg = std::env::temp_dir().join(format!("courtesy-{}.svg", std::process::id()));
    let (code, _, _) = run(&["world", "--kind", "home", "--seed", "3", "--svg", svg.to_str().unwrap()]);
    assert_eq!(code, 0);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("living-room") && text.contains("sofa"));
    std::fs::remove_file(svg).ok();
    let (code, _, stderr) = run(&["world", "--kind", "castle"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("unknown world `castle`"), "{stderr}");
    let (code, _, stderr) =
        run(&["world", "--kind", "restaurant", "--task", "fly", "--robot", "cook", "--export", "/tmp/x"]);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("`fly` is not among the responsibilities of `cook`") && stderr.contains("make-pasta"),
        "{stderr}"
    );
}

#[test]
fn simulate_json_has_the_documented_fields() {
    let (code, stdout, stderr) = run(&[
        "simulate",
        "--world",
        "restaurant",
        "--robots",
        "cook,cleaner",
        "--tasks-per-robot",
        "2",
        "--seed",
        "7",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let steps = v["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 4);
    let sum: f64 = steps.iter().map(|s| s["cost"].as_f64().unwrap()).sum();
    assert!((sum - v["total_cost"].as_f64().unwrap()).abs() < 1e-6);
    for s in steps {
        assert!(
            s["robot"].is_string()
                && s["task"].is_string()
                && s["help_calls"].is_u64()
                && s["plan"].is_array()
        );
    }
    let (code, _, stderr) = run(&["simulate", "--world", "restaurant", "--robots", "cook,chef"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("unknown robot `chef`") && stderr.contains("cook, server, cleaner"), "{stderr}");
}

#[test]
fn simulate_refuses_empty_runs() {
    let (code, _, stderr) = run(&["simulate", "--world", "home", "--tasks-per-robot", "0"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("at least 1"), "{stderr}");
    let (code, _, _) = run(&["simulate", "--world", "home", "--sequences", "0"]);
    assert_eq!(code, 1);
}

#[test]
fn bench_planner_reports_and_writes_json() {
    let suite = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/ipc").display().to_string();
    let json = std::env::temp_dir().join(format!("courtesy-bench-{}.json", std::process::id()));
    let args = [
        "bench-planner",
        "--suite",
        &suite,
        "--filter",
        "gripper/prob01",
        "--repeat",
        "1",
        "--json",
        json.to_str().unwrap(),
    ];
    let (code, stdout, _) = run(&args);
    assert_eq!(code, 0);
    assert!(
        stdout.contains("| gripper | prob01 | 11 |") && stdout.contains("1/1 solved, 0 invalid plans"),
        "{stdout}"
    );
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let row = &v["instances"][0];
    assert_eq!((row["cost"].as_u64(), row["valid"].as_bool()), (Some(11), Some(true)));
    std::fs::remove_file(json).ok();
    let (code, _, stderr) = run(&["bench-planner", "--suite", "/nonexistent"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("/nonexistent/instances.csv"), "{stderr}");
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("courtesy-cli-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    dir
}

#[test]
fn bench_writes_the_documented_json_csv_and_plot_and_resumes() {
    let out = temp_dir("bench");
    let json = out.join("summary.json");
    let args = [
        "bench",
        "--world",
        "restaurant",
        "--robots",
        "cook,cleaner",
        "--sequences",
        "2",
        "--tasks-per-robot",
        "2",
        "--seed",
        "5",
        "--threads",
        "1",
        "--out",
        out.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ];
    let (code, stdout, stderr) = run(&args);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("cook+cleaner (4 tasks per sequence)") && stdout.contains("paper: 838"),
        "{stdout}"
    );
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["world"], "restaurant");
    assert_eq!(v["seed"], 5);
    let config = &v["configs"][0];
    assert_eq!(config["robots"], json!(["cook", "cleaner"]));
    assert_eq!(config["sequences"], 2);
    for policy in ["myopic", "selfish", "courteous"] {
        let p = &config["policies"][policy];
        for field in [
            "mean_total_cost",
            "ci95",
            "mean_help_calls",
            "failed_tasks",
            "unsolvable_tasks",
            "failure_cost_pct",
            "mean_cost_without_failures",
            "zero_cost_tasks_pct",
        ] {
            assert!(p[field].is_number(), "{policy}.{field} missing: {p}");
        }
        let without = p["mean_cost_without_failures"].as_f64().unwrap();
        assert!(without <= p["mean_total_cost"].as_f64().unwrap() + 1e-9, "{p}");
    }
    // Failures and free tasks are reported for every policy of the row.
    for line in ["  failed tasks: myopic ", "  tasks at no cost (goal already held): myopic "] {
        let found =
            stdout.lines().find(|l| l.starts_with(line)).unwrap_or_else(|| panic!("no `{line}`:\n{stdout}"));
        assert!(found.contains("selfish ") && found.contains("courteous "), "{found}");
    }
    let csv = std::fs::read_to_string(out.join("restaurant.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for column in [
        "failed_tasks",
        "unsolvable_tasks",
        "failure_cost_pct",
        "mean_cost_without_failures",
        "zero_cost_tasks_pct",
    ] {
        assert!(header.contains(&column), "no CSV column {column}: {header:?}");
    }
    let svg = std::fs::read_to_string(out.join("restaurant-cook+cleaner.svg")).unwrap();
    assert_eq!(svg.matches("<polyline").count(), 3);
    // Run again: every sequence is already on disk, nothing is planned, the figures are the same.
    let (code, again, stderr) = run(&args);
    assert_eq!(code, 0, "{again}{stderr}");
    assert!(stderr.contains("resuming: 2/2 sequences already done"), "{stderr}");
    let first: Vec<&str> = stdout.lines().filter(|l| l.contains('±')).collect();
    let second: Vec<&str> = again.lines().filter(|l| l.contains('±')).collect();
    assert_eq!(first, second);
    // A shorter run reports on fewer sequences but keeps every finished one on disk.
    let mut shorter = args.to_vec();
    shorter[6] = "1";
    let (code, _, stderr) = run(&shorter);
    assert_eq!(code, 0, "{stderr}");
    let lines = std::fs::read_to_string(out.join("restaurant-cook+cleaner.jsonl")).unwrap();
    assert_eq!(lines.lines().count(), 3, "header and two sequences expected:\n{lines}");
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn bench_imagines_a_wide_pool_with_either_estimator_and_says_who_screened() {
    let out = temp_dir("bench-imagine");
    let o = out.to_str().unwrap();
    let args = |estimator: &'static str, best: &'static str| {
        let fixed = ["bench", "--robots", "cook,cleaner", "--sequences", "1", "--tasks-per-robot", "2"];
        let rest = ["--estimator", estimator, "--imagine", "--plan-best", best, "--out", o, "--threads", "1"];
        fixed.into_iter().chain(rest).collect::<Vec<_>>()
    };
    let (code, stdout, stderr) = run(&args("learned", "3"));
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.contains("learned estimator, imagined (pool 200, best 3 planned) sampling"), "{stdout}");
    let courteous = stdout.lines().skip_while(|l| !l.contains("courteous step phases")).nth(1).unwrap();
    assert!(courteous.contains(" imagined, ") && courteous.contains(" screened in"), "{courteous}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("restaurant.json")).unwrap()).unwrap();
    assert_eq!(v["sampling"], "imagined (pool 200, best 3 planned)");
    let proxies = &v["configs"][0]["policies"]["courteous"]["phases"]["proxies"];
    assert!(proxies["imagined"].as_f64().unwrap() >= proxies["screened_in"].as_f64().unwrap(), "{proxies}");
    assert!(proxies["planned"].as_f64().unwrap() <= 3.0, "{proxies}");
    // Another breadth is another setting: the results already there are not mixed in.
    let (code, _, stderr) = run(&args("learned", "4"));
    assert_eq!(code, 1);
    assert!(stderr.contains("holds results for other settings"), "{stderr}");
    // The oracle judges what the learned models screened in, and says so.
    std::fs::remove_dir_all(&out).ok();
    std::fs::create_dir_all(&out).unwrap();
    let (code, stdout, stderr) = run(&args("oracle", "2"));
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains(
            "oracle estimator, imagined (pool 200, best 2 planned, screened by the learned models)"
        ),
        "{stdout}"
    );
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn bench_caps_the_proxies_searches_as_a_setting_of_its_own() {
    let out = temp_dir("bench-proxy-expansions");
    let o = out.to_str().unwrap();
    let args = |caps: &'static str| {
        let fixed = ["bench", "--robots", "cook,server", "--sequences", "1", "--tasks-per-robot", "2"];
        let rest = ["--estimator", "learned", "--proxy-expansions", caps, "--out", o, "--threads", "1"];
        fixed.into_iter().chain(rest).collect::<Vec<_>>()
    };
    let (code, stdout, stderr) = run(&args("0,1"));
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("learned estimator, focused (proxies searched to 0,1 expansions) sampling"),
        "{stdout}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("restaurant.json")).unwrap()).unwrap();
    assert_eq!(v["sampling"], "focused (proxies searched to 0,1 expansions)");
    // One greedy expansion solves no proxy of these tasks: the base plan is every candidate.
    let proxies = &v["configs"][0]["policies"]["courteous"]["phases"]["proxies"];
    assert!(proxies["planned"].as_f64().unwrap() > 0.0, "{proxies}");
    assert_eq!(proxies["solved"].as_f64(), Some(0.0), "{proxies}");
    // Other caps are other settings; the default caps write the header they always wrote.
    let (code, _, stderr) = run(&args("300,1000"));
    assert_eq!(code, 1);
    assert!(stderr.contains("holds results for other settings"), "{stderr}");
    std::fs::remove_dir_all(&out).ok();
    std::fs::create_dir_all(&out).unwrap();
    let (code, _, stderr) = run(&args("300,1000"));
    assert_eq!(code, 0, "{stderr}");
    let header = std::fs::read_to_string(out.join("restaurant-cook+server.jsonl")).unwrap();
    assert!(!header.lines().next().unwrap().contains("proxy_expansions"), "{header}");
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn bench_refuses_bad_settings_with_clear_errors() {
    let out = temp_dir("bench-bad");
    let o = out.to_str().unwrap();
    let (code, _, stderr) = run(&["bench", "--robots", "cook,butler", "--sequences", "1", "--out", o]);
    assert_eq!(code, 1);
    assert!(stderr.contains("unknown robot `butler`"), "{stderr}");
    let (code, _, stderr) = run(&["bench", "--robots", "cook,cook", "--sequences", "1", "--out", o]);
    assert_eq!(code, 1);
    assert!(stderr.contains("robot `cook` is named twice"), "{stderr}");
    let (code, _, stderr) = run(&["bench", "--estimator", "psychic", "--sequences", "1", "--out", o]);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("'psychic' for '--estimator") && stderr.contains("expected `oracle` or `learned`"),
        "{stderr}"
    );
    let (code, _, stderr) = run(&["bench", "--world", "home", "--table2", "--out", o]);
    assert_eq!(code, 1);
    assert!(stderr.contains("--world restaurant"), "{stderr}");
    let (code, _, stderr) = run(&["bench", "--screen", "--sequences", "1", "--out", o]);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("--screen") && stderr.contains("use --estimator learned (not oracle)"),
        "{stderr}"
    );
    let learned = ["bench", "--estimator", "learned", "--sequences", "1", "--out", o];
    let (code, _, stderr) = run(&[&learned[..], &["--imagine", "--plan-best", "0"]].concat());
    assert_eq!(code, 1);
    assert!(stderr.contains("--pool and --plan-best must be at least 1"), "{stderr}");
    let (code, _, stderr) = run(&[&learned[..], &["--imagine", "--screen"]].concat());
    assert_eq!(code, 1);
    assert!(stderr.contains("pick one"), "{stderr}");
    let (code, _, stderr) = run(&[&learned[..], &["--pool", "10"]].concat());
    assert_eq!(code, 1);
    assert!(stderr.contains("--imagine"), "--pool without --imagine: {stderr}");
    for caps in ["300", "0,0", "many,1000"] {
        let (code, _, stderr) = run(&[&learned[..], &["--proxy-expansions", caps]].concat());
        assert_eq!(code, 1);
        assert!(stderr.contains("--proxy-expansions") && stderr.contains(&format!("`{caps}`")), "{stderr}");
    }
    // Results of other settings in --out are not mixed in silently.
    let args = ["bench", "--robots", "cook", "--sequences", "1", "--tasks-per-robot", "1", "--out", o];
    assert_eq!(run(&args).0, 0);
    let (code, _, stderr) =
        run(&["bench", "--robots", "cook", "--sequences", "1", "--tasks-per-robot", "2", "--out", o]);
    assert_eq!(code, 1);
    assert!(stderr.contains("holds results for other settings") && stderr.contains("--fresh"), "{stderr}");
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn simulate_courteous_explains_its_choices() {
    let (code, stdout, stderr) = run(&[
        "simulate",
        "--world",
        "restaurant",
        "--robots",
        "cook,server",
        "--tasks-per-robot",
        "1",
        "--seed",
        "1",
        "--policy",
        "courteous",
        "--explain",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("policy courteous"), "{stdout}");
    assert!(stdout.contains("(base plan)") && stdout.contains("+ V_ap [cook "), "{stdout}");
    assert_eq!(stdout.lines().filter(|l| l.trim_start().starts_with("* ")).count(), 1, "{stdout}");
    let (code, _, stderr) = run(&["simulate", "--world", "home", "--policy", "polite"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("unknown policy `polite`"), "{stderr}");
}

#[test]
fn datagen_writes_labelled_graphs_resumes_and_refuses_bad_settings() {
    let dir = std::env::temp_dir().join(format!("courtesy-datagen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("cook.safetensors");
    let o = out.to_str().unwrap();
    let args = [
        "datagen",
        "--world",
        "restaurant",
        "--robot",
        "cook",
        "--states",
        "5",
        "--seed",
        "3",
        "--states-per-world",
        "2",
        "--chunk",
        "2",
        "--out",
        o,
    ];
    let (code, stdout, stderr) = run(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("5 states of 3 worlds, robot cook"), "{stdout}");
    let (info, samples) = courtesy_core::run::dataset::decode(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!((info.robot.as_str(), info.seed, samples.len()), ("cook", 3, 5));
    assert_eq!(samples.iter().map(|s| s.world_seed).collect::<Vec<_>>(), vec![3, 3, 4, 4, 5]);
    // Chunk by chunk, or all at once: the same file.
    let first = std::fs::read(&out).unwrap();
    let (code, _, stderr) = run(&[&args[..11], &["--chunk", "5", "--out", o]].concat());
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(std::fs::read(&out).unwrap(), first);
    // An interrupted run carries on from its finished chunks (here a planted one, to see it
    // is kept rather than made again).
    let planted = dir.join("planted.safetensors");
    let (code, _, _) = run(&[
        "datagen",
        "--world",
        "restaurant",
        "--robot",
        "cook",
        "--states",
        "2",
        "--seed",
        "9",
        "--out",
        planted.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let parts = dir.join("cook.safetensors.parts");
    std::fs::create_dir_all(&parts).unwrap();
    std::fs::write(parts.join("settings"), "restaurant cook 3 2 2").unwrap();
    std::fs::copy(&planted, parts.join("chunk-00000.safetensors")).unwrap();
    let (code, _, stderr) = run(&args);
    assert_eq!(code, 0, "{stderr}");
    let (_, resumed) = courtesy_core::run::dataset::decode(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(resumed.iter().map(|s| s.world_seed).collect::<Vec<_>>(), vec![9, 9, 4, 4, 5]);
    assert!(!parts.exists(), "the parts are cleared once joined");
    // A parts folder of another run is not mixed in.
    std::fs::create_dir_all(&parts).unwrap();
    std::fs::write(parts.join("settings"), "home living 1 20 200").unwrap();
    let (code, _, stderr) = run(&args);
    assert_eq!(code, 1);
    assert!(stderr.contains("holds chunks of another run"), "{stderr}");
    let (code, _, stderr) =
        run(&["datagen", "--world", "restaurant", "--robot", "chef", "--states", "1", "--out", o]);
    assert_eq!(code, 1);
    assert!(stderr.contains("unknown robot `chef`"), "{stderr}");
    // Candidate groups: the ends of one step's candidates share their group, and a run of
    // single states does not resume one of groups.
    std::fs::remove_dir_all(&parts).ok();
    let grouped = dir.join("grouped.safetensors");
    let g = grouped.to_str().unwrap();
    let (code, stdout, stderr) = run(&[&args[..11], &["--candidate-groups", "--out", g]].concat());
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("in 5 candidate groups of 3 worlds"), "{stdout}");
    let (_, samples) = courtesy_core::run::dataset::decode(&std::fs::read(&grouped).unwrap()).unwrap();
    assert!(samples.len() > 5, "some step had candidates besides its base plan: {}", samples.len());
    assert!(samples.windows(2).all(|w| w[0].group <= w[1].group));
    assert_eq!(samples.iter().map(|s| s.group).collect::<std::collections::BTreeSet<_>>().len(), 5);
    std::fs::create_dir_all(&parts).unwrap();
    std::fs::write(parts.join("settings"), "restaurant cook 3 2 2 candidate-groups").unwrap();
    let (code, _, stderr) = run(&args);
    assert_eq!(code, 1);
    assert!(stderr.contains("holds chunks of another run"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

fn model_file(world: &str, file: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(world)
        .join(file)
        .display()
        .to_string()
}

#[test]
fn model_checks_parity_and_refuses_foreign_or_corrupt_files() {
    let (code, stdout, stderr) =
        run(&["model", "--world", "home", "--robot", "living", &model_file("home", "living.onnx")]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("max |tract - PyTorch|") && stdout.contains("tolerance 1e-4 + 1e-5 x |PyTorch|"),
        "{stdout}"
    );
    // Another robot's model, another robot's fixture, a file that is not ONNX.
    let (code, _, stderr) =
        run(&["model", "--world", "home", "--robot", "kitchen", &model_file("home", "living.onnx")]);
    assert_eq!(code, 1);
    assert!(stderr.contains("made for robot `living`, not `kitchen`"), "{stderr}");
    let (code, _, stderr) = run(&[
        "model",
        "--world",
        "home",
        "--robot",
        "living",
        &model_file("home", "living.onnx"),
        "--parity",
        &model_file("home", "kitchen.parity.json"),
    ]);
    assert_eq!(code, 1);
    assert!(stderr.contains("parity failed"), "{stderr}");
    for (fixture, says) in [
        ("no-graphs", "holds no graph"),
        ("no-nodes", "holds no graph"),
        ("huge-shape", "tensor sizes do not match"),
        ("empty-mask", "graph 0 has no real node"),
    ] {
        let parity = fixtures().join(format!("models/{fixture}.parity.json")).display().to_string();
        let model = model_file("home", "living.onnx");
        for extra in [&[][..], &["--throughput", "4"][..]] {
            let args =
                [&["model", "--world", "home", "--robot", "living", &model, "--parity", &parity][..], extra]
                    .concat();
            let (code, _, stderr) = run(&args);
            assert_eq!(code, 1, "{fixture}: {stderr}");
            assert!(stderr.contains(says) && !stderr.contains("panicked"), "{fixture}: {stderr}");
        }
    }
    let corrupt = fixtures().join("models/corrupt.onnx").display().to_string();
    let (code, _, stderr) = run(&["model", "--world", "home", "--robot", "living", &corrupt]);
    assert_eq!(code, 1);
    assert!(stderr.contains("not a readable ONNX model"), "{stderr}");
}

#[test]
fn simulate_scenario_uses_the_scenarios_estimator_unless_told() {
    let text = "w=restaurant&s=2&r=cook.server&t=cook:make-oats;server:serve-food:table1";
    let totals = |args: &[&str]| -> serde_json::Value {
        let (code, stdout, stderr) = run(args);
        assert_eq!(code, 0, "{stderr}");
        serde_json::from_str::<serde_json::Value>(&stdout).unwrap()["totals"].clone()
    };
    let learned = totals(&["simulate", "--scenario", text, "--json"]);
    let oracle = format!("{text}&est=oracle");
    let told = totals(&["simulate", "--scenario", &oracle, "--estimator", "learned", "--json"]);
    assert_eq!(learned, told);
    let oracle_scenario = totals(&["simulate", "--scenario", &oracle, "--json"]);
    let oracle_told = totals(&["simulate", "--scenario", text, "--estimator", "oracle", "--json"]);
    assert_eq!(oracle_scenario, oracle_told);
    let (code, _, stderr) = run(&["simulate", "--scenario", text, "--estimator", "psychic"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("unknown estimator `psychic`"), "{stderr}");
}

#[test]
fn simulate_scenario_shows_a_free_robots_interludes_outside_the_totals() {
    let text =
        "w=restaurant&s=1&r=cook.server.cleaner&free=cleaner&t=cook:make-coffee;server:serve-coffee:table1";
    let (code, stdout, stderr) = run(&["simulate", "--scenario", text]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("(cleaner free, readying the courteous world)"), "{stdout}");
    let (code, json, stderr) = run(&["simulate", "--scenario", text, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let interludes = v["interludes"].as_array().unwrap();
    // The free robot acts after every second task, in the courteous world only (here it does).
    assert_eq!(interludes.len(), 1, "{interludes:?}");
    for i in interludes {
        assert_eq!((i["robot"].as_str(), i["step"].as_u64()), (Some("cleaner"), Some(2)));
        assert!(stdout.contains(&format!(
            "then cleaner (free, courteous world only, {:.1} s)",
            i["cost"].as_f64().unwrap()
        )));
    }
    let (code, _, stderr) = run(&["simulate", "--scenario", &format!("{text};cleaner:clear-containers")]);
    assert_eq!(code, 1);
    assert!(stderr.contains("`cleaner` is the free robot"), "{stderr}");
}

#[test]
fn usage_errors_exit_1_in_every_verb_and_help_exits_0() {
    let (d, p) = kitchen();
    for args in [
        vec!["plan", "--domain", &d, "--problem", &p, "--search", "dfs"],
        vec!["plan", "--domain", &d, "--problem", &p, "--time-limit", "0"],
        vec!["plan", "--domain", &d, "--problem", &p, "--max-expansions", "0"],
        vec!["plan", "--domain", &d],
        vec!["validate", "--domain", &d, "--problem", &p],
        vec!["bench-planner", "--repeat", "x"],
        vec!["world", "--kind", "castle"],
        vec!["simulate", "--world", "home", "--scenario", "w=home&s=1"],
        vec!["simulate", "--world", "home", "--policy", "polite"],
        vec!["bench", "--world", "home", "--estimator", "psychic"],
        vec!["datagen", "--world", "home"],
        vec!["model", "--robot", "cook"],
        vec!["fly"],
    ] {
        let (code, _, stderr) = run(&args);
        assert_eq!(code, 1, "{args:?}: {stderr}");
        assert!(!stderr.trim().is_empty(), "{args:?} said nothing");
    }
    let (code, stdout, _) = run(&["plan", "--help"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("--max-expansions"), "{stdout}");
}

#[test]
fn a_closed_stdout_ends_quietly_and_a_full_disk_is_reported() {
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_courtesy"))
        .args(["world", "--kind", "restaurant", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    if let Ok(full) = std::fs::File::create("/dev/full") {
        let out = Command::new(env!("CARGO_BIN_EXE_courtesy"))
            .args(["world", "--kind", "home"])
            .stdout(full)
            .output()
            .unwrap();
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains("cannot write the output"), "{stderr}");
    }
}

#[test]
fn overflowing_and_impossible_sizes_are_refused_not_panicked_on() {
    let (code, _, stderr) =
        run(&["simulate", "--world", "home", "--seed", "18446744073709551615", "--sequences", "2"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("overflows"), "{stderr}");
    let (code, _, stderr) = run(&["simulate", "--world", "home", "--tasks-per-robot", "1000000000"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("more than the 100000 tasks a sequence may have"), "{stderr}");
    let (code, _, stderr) = run(&["world", "--kind", "restaurant", "--robots", "cook,,ghost"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("an empty robot name"), "{stderr}");
}

#[test]
fn outputs_in_missing_folders_are_refused_before_any_work() {
    let missing = std::env::temp_dir().join(format!("courtesy-missing-{}", std::process::id()));
    let json = missing.join("x.json");
    let clock = std::time::Instant::now();
    let scratch = temp_dir("missing-json");
    let (code, _, stderr) = run(&[
        "bench",
        "--world",
        "home",
        "--sequences",
        "100",
        "--out",
        scratch.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    std::fs::remove_dir_all(&scratch).ok();
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("does not exist"), "{stderr}");
    assert!(clock.elapsed().as_secs() < 30, "the run went ahead before the check");
    let out = missing.join("d.safetensors");
    let (code, _, stderr) = run(&[
        "datagen",
        "--world",
        "home",
        "--robot",
        "living",
        "--states",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("does not exist"), "{stderr}");
    assert!(!missing.exists(), "datagen created the folder");
}

#[test]
fn bench_planner_refuses_missing_instances_and_garbage_references() {
    let suites = fixtures().join("suites");
    let suite = suites.join("missing-instance");
    let (code, stdout, stderr) = run(&["bench-planner", "--suite", suite.to_str().unwrap(), "--repeat", "1"]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stdout.contains("could not run: gripper/prob99"), "{stdout}");
    let suite = suites.join("no-reference");
    let (code, stdout, stderr) = run(&["bench-planner", "--suite", suite.to_str().unwrap(), "--repeat", "1"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("no reference figures") && !stdout.contains("NaN"), "{stdout}");
    let suite = suites.join("garbage-results");
    let (code, _, stderr) = run(&["bench-planner", "--suite", suite.to_str().unwrap(), "--repeat", "1"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("is not a results table"), "{stderr}");
    let suite = ipc("");
    let (code, _, stderr) = run(&["bench-planner", "--suite", &suite, "--filter", "no-such-domain"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("matches --filter no-such-domain"), "{stderr}");
}

#[test]
fn grounding_stops_at_its_bound_naming_the_action() {
    let f = fixtures();
    let (d, p) = (f.join("huge/domain.pddl"), f.join("huge/problem.pddl"));
    let (d, p) = (d.to_str().unwrap(), p.to_str().unwrap());
    let (code, _, stderr) = run(&["plan", "--domain", d, "--problem", p, "--max-operators", "1000"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("action `touch`: grounding stopped at 1000 reachable action instances")
            && stderr.contains("allow 656100000000"),
        "{stderr}"
    );
    // The default bound holds too, in seconds, not the minutes and gigabytes of grounding it all.
    let clock = std::time::Instant::now();
    let (code, _, stderr) = run(&["plan", "--domain", d, "--problem", p]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("grounding stopped at 2000000"), "{stderr}");
    assert!(clock.elapsed().as_secs() < 60, "took {:?}", clock.elapsed());
    let (code, _, stderr) = run(&["plan", "--domain", d, "--problem", p, "--max-operators", "0"]);
    assert_eq!(code, 1, "{stderr}");
}

fn bounds(dir: &str) -> (String, String) {
    let f = fixtures().join("bounds").join(dir);
    (f.join("domain.pddl").display().to_string(), f.join("problem.pddl").display().to_string())
}

#[test]
fn the_time_limit_covers_grounding_and_search() {
    // 810,000 operators take about two seconds to ground: the limit stops grounding itself.
    let (d, p) = bounds("wide");
    let (code, stdout, stderr) = run(&["plan", "--domain", &d, "--problem", &p, "--time-limit", "0.2"]);
    assert_eq!(code, 3, "{stdout}{stderr}");
    assert!(stdout.starts_with("; no plan: time limit reached while grounding ("), "{stdout}");
    let (code, stdout, _) = run(&["plan", "--domain", &d, "--problem", &p, "--time-limit", "0.2", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!((code, &v["outcome"], &v["limit"]), (3, &json!("limit-reached"), &json!("time")), "{stdout}");
    // Grounded in a tenth of a second, but each expansion evaluates 65,536 successors over as
    // many operators: the clock is read between evaluations, not only between expansions.
    let (d, p) = bounds("many-facts");
    let (code, stdout, _) = run(&["plan", "--domain", &d, "--problem", &p, "--time-limit", "1"]);
    assert_eq!(code, 3, "{stdout}");
    assert!(stdout.contains("; no plan: time limit reached after 1 expansions"), "{stdout}");
}

#[test]
fn the_search_stops_at_its_memory_limit() {
    let (d, p) = bounds("many-facts");
    let (code, stdout, _) = run(&["plan", "--domain", &d, "--problem", &p, "--max-memory-mb", "1"]);
    assert_eq!(code, 3, "{stdout}");
    assert!(stdout.contains("; no plan: memory limit reached after"), "{stdout}");
    let (code, _, stderr) = run(&["plan", "--domain", &d, "--problem", &p, "--max-memory-mb", "0"]);
    assert_eq!(code, 1, "{stderr}");
}

#[test]
fn grounding_gives_up_on_work_that_makes_nothing() {
    let (d, p) = bounds("rejecting");
    let (code, _, stderr) = run(&["plan", "--domain", &d, "--problem", &p]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("action `touch`: grounding stopped after 128000000 steps"), "{stderr}");
    let (d, p) = bounds("quantified");
    let (code, _, stderr) = run(&["plan", "--domain", &d, "--problem", &p]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("action `finish`: more than 100000 literals"), "{stderr}");
}

#[test]
fn devices_are_not_read_as_files() {
    let (_, p) = kitchen();
    let (code, _, stderr) = run(&["plan", "--domain", "/dev/zero", "--problem", &p]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("`/dev/zero` is not a file"), "{stderr}");
}

#[test]
fn the_validator_gives_up_on_quantifiers_it_cannot_finish() {
    // After 900 steps every `linked` atom holds, and `finish`'s precondition quantifies over
    // 30^6 assignments, all true: the validator stops at its bound, a limit (3), not a verdict.
    let (d, p) = bounds("quantified");
    let plan = fixtures().join("bounds/quantified/all-linked.plan").display().to_string();
    let (code, stdout, _) = run(&["validate", "--domain", &d, "--problem", &p, "--plan", &plan]);
    assert_eq!(code, 3, "{stdout}");
    assert_eq!(
        stdout,
        "not checked: step 901: checking it took more than 10000000 steps (assignments of quantified variables and atoms built); the validator gave up\n"
    );
    let (code, stdout, _) = run(&["validate", "--domain", &d, "--problem", &p, "--plan", &plan, "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!((code, &v["valid"], &v["error"]["step"]), (3, &json!(null), &json!(901)), "{stdout}");
}
