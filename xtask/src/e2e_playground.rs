//! The end-to-end test's PDDL playground part: tasks the site does not ship (held out from its
//! examples) pasted into the editors, planned in the page's worker, each plan's cost compared with
//! `courtesy plan`'s for the same search and heuristic; a malformed domain located where the CLI
//! locates it and underlined in the editor; a long search showing its progress and stopped; a
//! plan validated, and a broken one refused at the step `courtesy validate` names; the task
//! shared by link and reopened from it; a domain and a problem opened from files, and the plan
//! downloaded as the file `courtesy plan --out` writes.

use crate::e2e::{all_named, check, cli_output, save, Cli, SET_VALUE};
use crate::webdriver::Browser;
use serde_json::{json, Value};
use std::path::Path;
use std::time::{Duration, Instant};

/// Held-out tasks (none is among the site's examples), with the searches to compare.
const HELD_OUT: [(&str, &str, &str, &str); 3] = [
    ("blocks/domain.pddl", "blocks/probBLOCKS-6-0.pddl", "astar", "ff"),
    ("elevators-opt08-strips/domain.pddl", "elevators-opt08-strips/p02.pddl", "lazy-gbfs", "ff"),
    ("logistics00/domain.pddl", "logistics00/probLOGISTICS-5-0.pddl", "gbfs", "add"),
];

/// A task whose blind search runs for many seconds: the one Stop is tried on.
const LONG: (&str, &str) = ("logistics00/domain.pddl", "logistics00/probLOGISTICS-9-0.pddl");

const PLAN_TIMEOUT: Duration = Duration::from_secs(120);

/// Sets a text area's text as typing does (an `input` event).
const TYPE: &str = "const e = document.querySelector(arguments[0]); if (!e) return false; \
    e.value = arguments[1]; e.dispatchEvent(new Event('input', { bubbles: true })); return true;";

/// The playground's state: idle or not, the status, and the last result.
const SHOWN: &str = "const p = document.querySelector('.playground'); const r = document.getElementById('play-result'); \
    const s = document.getElementById('play-status'); const v = document.getElementById('play-validation'); \
    return { busy: p.dataset.busy, state: s.dataset.state, expanded: Number(s.dataset.expanded), status: s.textContent, \
      outcome: r ? r.dataset.outcome : null, cost: r && r.dataset.cost ? Number(r.dataset.cost) : null, \
      valid: v ? v.dataset.valid : null, step: v && v.dataset.step ? Number(v.dataset.step) : null, verdict: v ? v.textContent : null };";

fn ipc(cli: &Cli, path: &str) -> Result<String, String> {
    let p = cli.root.join("tests/ipc").join(path);
    std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))
}

fn shown(b: &Browser) -> Result<Value, String> {
    b.eval(SHOWN, json!([]))
}

/// Answers the playground has had (it counts each plan, verdict or error it shows).
fn answers(b: &Browser) -> Result<u64, String> {
    let v = b.eval("return Number(document.querySelector('.playground').dataset.answers);", json!([]))?;
    v.as_u64().ok_or_else(|| format!("the playground counts no answers: {v}"))
}

/// Clicks `button` and waits for the playground's next answer; returns what it shows and the
/// wall time.
fn answer_to(b: &Browser, button: &str) -> Result<(Value, f64), String> {
    let before = answers(b)?;
    let clock = Instant::now();
    b.click(button)?;
    let script = format!(
        "const p = document.querySelector('.playground'); return Number(p.dataset.answers) > {before} && p.dataset.busy === 'false';"
    );
    b.wait_for(&format!("an answer to {button}"), &script, PLAN_TIMEOUT)?;
    Ok((shown(b)?, clock.elapsed().as_secs_f64() * 1e3))
}

fn plan(b: &Browser) -> Result<(Value, f64), String> {
    answer_to(b, "#play-run")
}

fn validate(b: &Browser) -> Result<Value, String> {
    answer_to(b, "#play-validate").map(|(v, _)| v)
}

/// `courtesy plan --json` on tests/ipc files.
fn cli_plan(cli: &Cli, domain: &str, problem: &str, search: &str, heuristic: &str) -> Result<Value, String> {
    let (d, p) = (format!("tests/ipc/{domain}"), format!("tests/ipc/{problem}"));
    let out = cli_output(
        cli,
        &["plan", "--domain", &d, "--problem", &p, "--search", search, "--heuristic", heuristic, "--json"],
    )?;
    serde_json::from_slice(&out.stdout).map_err(|e| format!("`courtesy plan` on {problem}: {e}"))
}

/// A held-out task opened from its files (as a user picks them), planned, and its plan downloaded:
/// the file is byte for byte what `courtesy plan --out` writes for the same options.
fn files(cli: &Cli, b: &Browser) -> Result<Value, String> {
    let (domain, problem, search, heuristic) = HELD_OUT[1];
    for (which, file) in [("domain", domain), ("problem", problem)] {
        let path = cli.root.join("tests/ipc").join(file);
        b.keys(&format!("input[type=file][aria-label='open a {which} file']"), &path.to_string_lossy())?;
        let script = format!("return document.getElementById('play-{which}').value === arguments[0];");
        let want = ipc(cli, file)?.replace("\r\n", "\n");
        b.wait_for(
            &format!("the {which} file read into its editor"),
            &script.replace("arguments[0]", &serde_json::to_string(&want).expect("a string")),
            Duration::from_secs(10),
        )?;
    }
    b.eval(SET_VALUE, json!(["#play-search", search]))?;
    b.eval(SET_VALUE, json!(["#play-heuristic", heuristic]))?;
    let (page, _) = plan(b)?;
    check(page["outcome"] == json!("plan"), format!("{problem} opened from files: no plan: {page}"))?;
    let dir = std::env::temp_dir().join(format!("courtesy-e2e-downloads-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    b.cdp(
        "Browser.setDownloadBehavior",
        json!({ "behavior": "allow", "downloadPath": dir.to_string_lossy() }),
    )?;
    b.click("#play-download")?;
    let file = dir.join("plan.ipc");
    let clock = Instant::now();
    // Chromium writes `plan.ipc.crdownload` first and renames it when done.
    while !file.exists() && clock.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(100));
    }
    let downloaded = std::fs::read(&file)
        .map_err(|e| format!("the plan was not downloaded to {}: {e}", file.display()))?;
    let out_file = dir.join("cli.plan");
    let (d, p) = (format!("tests/ipc/{domain}"), format!("tests/ipc/{problem}"));
    let out = cli_output(
        cli,
        &[
            "plan",
            "--domain",
            &d,
            "--problem",
            &p,
            "--search",
            search,
            "--heuristic",
            heuristic,
            "--out",
            &out_file.to_string_lossy(),
        ],
    )?;
    check(
        out.status.success(),
        format!("`courtesy plan --out` failed: {}", String::from_utf8_lossy(&out.stderr)),
    )?;
    let written = std::fs::read(&out_file).map_err(|e| e.to_string())?;
    let _ = std::fs::remove_dir_all(&dir);
    check(
        downloaded == written,
        format!(
            "the downloaded plan is not `courtesy plan --out`'s:\n{}\n---\n{}",
            String::from_utf8_lossy(&downloaded),
            String::from_utf8_lossy(&written)
        ),
    )?;
    eprintln!(
        "e2e: playground {problem} opened from files, planned at cost {}, downloaded as `courtesy plan --out` writes it ({} bytes)",
        page["cost"],
        downloaded.len()
    );
    Ok(
        json!({ "problem": problem, "search": search, "heuristic": heuristic, "cost": page["cost"], "opened_from_files": true, "downloaded_bytes": downloaded.len() }),
    )
}

/// Reloads the page and waits for the new one's playground (the old page has one too: the
/// playground is drawn even while hidden).
fn reload(b: &Browser) -> Result<(), String> {
    b.eval("window.__stale = true; location.reload(); return true;", json!([]))?;
    b.wait_for(
        "the reloaded playground",
        "return !window.__stale && !!document.getElementById('play-run');",
        PLAN_TIMEOUT,
    )
    .map(|_| ())
}

/// Runs the playground's checks; returns what they measured.
pub fn run(cli: &Cli, b: &Browser, base: &str, shots: &Path) -> Result<Value, String> {
    b.resize(1400, 1300)?;
    b.goto(&format!("{base}#play"))?;
    reload(b)?;
    check(
        b.eval("return document.getElementById('tab-playground').getAttribute('aria-selected');", json!([]))?
            == json!("true"),
        "a #play link did not open the playground tab",
    )?;
    all_named(b, "the playground")?;

    // Held-out tasks: the page's cost is the CLI's.
    let mut compared = Vec::new();
    for (domain, problem, search, heuristic) in HELD_OUT {
        b.eval(TYPE, json!(["#play-domain", ipc(cli, domain)?]))?;
        b.eval(TYPE, json!(["#play-problem", ipc(cli, problem)?]))?;
        b.eval(SET_VALUE, json!(["#play-search", search]))?;
        b.eval(SET_VALUE, json!(["#play-heuristic", heuristic]))?;
        let (page, ms) = plan(b)?;
        let native = cli_plan(cli, domain, problem, search, heuristic)?;
        check(page["outcome"] == json!("plan"), format!("{problem}: the page found no plan: {page}"))?;
        check(
            page["cost"] == native["cost"],
            format!(
                "{problem} ({search}, {heuristic}): the page's plan costs {}, the CLI's {}",
                page["cost"], native["cost"]
            ),
        )?;
        let steps = b.eval(
            "return [...document.querySelectorAll('#play-steps tbody td code')].map(c => c.textContent);",
            json!([]),
        )?;
        check(
            steps == native["plan"],
            format!("{problem}: the page's plan {steps} is not the CLI's {}", native["plan"]),
        )?;
        eprintln!(
            "e2e: playground {problem} ({search}, {heuristic}): cost {} as the CLI's, {ms:.0} ms in the page",
            page["cost"]
        );
        compared.push(json!({ "problem": problem, "search": search, "heuristic": heuristic, "cost": page["cost"], "page_ms": ms }));
    }
    save(shots, "playground-plan.png", b.screenshot()?)?;

    // Validation: the CLI's plan of the last task is valid at its cost; with a step dropped it is
    // refused at the step `courtesy validate` names.
    let (domain, problem, search, heuristic) = HELD_OUT[2];
    let native = cli_plan(cli, domain, problem, search, heuristic)?;
    let steps: Vec<String> = native["plan"]
        .as_array()
        .map(|a| a.iter().filter_map(|s| s.as_str().map(str::to_string)).collect())
        .unwrap_or_default();
    b.eval(TYPE, json!(["#play-plan", steps.join("\n")]))?;
    let validated = validate(b)?;
    check(
        validated["valid"] == json!("true")
            && validated["verdict"].as_str().unwrap_or("").contains(&format!("cost {}", native["cost"])),
        format!("the CLI's plan was not valid at its cost in the page: {validated}"),
    )?;
    check(steps.len() >= 3, format!("the CLI's plan of {problem} has {} steps", steps.len()))?;
    let broken = [&steps[..1], &steps[2..]].concat().join("\n");
    b.eval(TYPE, json!(["#play-plan", broken.clone()]))?;
    let refused = validate(b)?;
    let plan_file = std::env::temp_dir().join(format!("courtesy-e2e-broken-{}.plan", std::process::id()));
    std::fs::write(&plan_file, &broken).map_err(|e| e.to_string())?;
    let (d, p) = (format!("tests/ipc/{domain}"), format!("tests/ipc/{problem}"));
    let out = cli_output(
        cli,
        &["validate", "--domain", &d, "--problem", &p, "--plan", &plan_file.to_string_lossy(), "--json"],
    )?;
    let _ = std::fs::remove_file(&plan_file);
    let cli_verdict: Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("`courtesy validate --json`: {e}"))?;
    check(
        refused["valid"] == json!("false") && refused["step"] == cli_verdict["error"]["step"],
        format!("a plan with step 2 dropped: the page says {refused}, the CLI {cli_verdict}"),
    )?;
    eprintln!(
        "e2e: playground validation: the CLI's plan is valid, a broken one refused at step {}",
        refused["step"]
    );

    // A malformed domain: located where the CLI locates it, and underlined in the editor.
    let broken_domain = "tests/fixtures/broken/undeclared-predicate.pddl";
    let text = std::fs::read_to_string(cli.root.join(broken_domain)).map_err(|e| e.to_string())?;
    b.eval(TYPE, json!(["#play-domain", text]))?;
    plan(b)?;
    let error = b.wait_for(
        "the domain's error",
        "const e = document.querySelector('.play-error[data-which=domain]'); const m = document.querySelector('mark.error-span'); \
         if (!e || !m) return null; const a = document.getElementById('play-domain').getBoundingClientRect(); \
         const r = m.getBoundingClientRect(); \
         return { line: Number(e.dataset.line), column: Number(e.dataset.column), said: e.textContent, marked: m.textContent, \
           inside: r.width > 0 && r.left >= a.left && r.right <= a.right && r.top >= a.top && r.bottom <= a.bottom };",
        PLAN_TIMEOUT,
    )?;
    let out =
        cli_output(cli, &["plan", "--domain", broken_domain, "--problem", "tests/fixtures/ok/problem.pddl"])?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    let at = format!("{broken_domain}:{}:{}", error["line"], error["column"]);
    check(
        stderr.contains(&format!("{at}\n")) || stderr.contains(&format!("{at}:")),
        format!("the page locates the error at {at}, the CLI says: {stderr}"),
    )?;
    check(error["inside"] == json!(true), format!("the underline is not drawn inside the editor: {error}"))?;
    eprintln!(
        "e2e: playground error at line {}, column {} as the CLI's, `{}` underlined",
        error["line"], error["column"], error["marked"]
    );
    save(shots, "playground-error.png", b.screenshot()?)?;

    // A long blind search: its count goes up, Stop ends it, and the next Plan runs again.
    b.eval(TYPE, json!(["#play-domain", ipc(cli, LONG.0)?]))?;
    b.eval(TYPE, json!(["#play-problem", ipc(cli, LONG.1)?]))?;
    b.eval(SET_VALUE, json!(["#play-search", "astar"]))?;
    b.eval(SET_VALUE, json!(["#play-heuristic", "blind"]))?;
    b.click("#play-run")?;
    let progress = b.wait_for(
        "the search's progress",
        "const s = document.getElementById('play-status'); return s.dataset.state === 'running' && Number(s.dataset.expanded) > 0 ? s.textContent : null;",
        PLAN_TIMEOUT,
    )?;
    b.click("#play-stop")?;
    let stopped = b.wait_for(
        "the search to stop",
        "const s = document.getElementById('play-status'); return s.dataset.state === 'stopped' ? Number(s.dataset.expanded) : null;",
        Duration::from_secs(10),
    )?;
    eprintln!(
        "e2e: playground Stop: {} then stopped after {stopped} expansions",
        progress.as_str().unwrap_or("")
    );
    b.eval(SET_VALUE, json!(["#play-example", "0"]))?;
    b.eval(SET_VALUE, json!(["#play-heuristic", "ff"]))?;
    let (after, _) = plan(b)?;
    check(after["outcome"] == json!("plan"), format!("after Stop, Plan found nothing: {after}"))?;

    // Shared by link: the held-out task reopens from the address bar with its options.
    let (domain, problem, search, heuristic) = HELD_OUT[0];
    b.eval(TYPE, json!(["#play-domain", ipc(cli, domain)?]))?;
    b.eval(TYPE, json!(["#play-problem", ipc(cli, problem)?]))?;
    b.eval(SET_VALUE, json!(["#play-search", search]))?;
    b.eval(SET_VALUE, json!(["#play-heuristic", heuristic]))?;
    b.click("#play-share")?;
    b.wait_for("the link", "return location.hash.length > 200;", Duration::from_secs(10))?;
    let shared = b.eval("return location.hash.length - 1;", json!([]))?.as_u64().unwrap_or(0);
    all_named(b, "the playground with a plan and a link")?;
    reload(b)?;
    let reopened = b.eval(
        "return [document.getElementById('play-problem').value, document.getElementById('play-search').value, document.getElementById('play-heuristic').value];",
        json!([]),
    )?;
    check(
        reopened == json!([ipc(cli, problem)?, search, heuristic]),
        "the shared link did not reopen the task with its search and heuristic",
    )?;
    let (again, _) = plan(b)?;
    check(
        again["cost"] == compared[0]["cost"],
        format!("the shared task planned to {}, not {}", again["cost"], compared[0]["cost"]),
    )?;
    eprintln!("e2e: playground link of {shared} characters reopens {problem}");
    let opened = files(cli, b)?;

    Ok(json!({
        "held_out": compared,
        "opened_and_downloaded": opened,
        "validated_cost": native["cost"],
        "refused_at_step": refused["step"],
        "error_at": [error["line"], error["column"]],
        "stopped_after_expansions": stopped,
        "shared_link_chars": shared,
    }))
}
