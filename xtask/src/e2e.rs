//! `cargo xtask e2e`: the page in a real browser. Serves `dist/`, starts ChromeDriver and
//! headless Chromium, then does what a user does — edits the kitchen by mouse and keyboard,
//! makes an invalid edit, toggles a robot, steps tasks (chosen, random, "Run N"), hovers a
//! candidate, undoes, reloads the link — and checks that every cost the page shows is the CLI's
//! for the same scenario (`courtesy simulate --scenario … --json`). Screenshots and a report
//! with the measured timings go to the screenshots folder.

use crate::serve;
use crate::webdriver::Browser;
use serde_json::{json, Value};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const STEP_TIMEOUT: Duration = Duration::from_secs(180);

pub(crate) struct Driver(Child);

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_port() -> Result<u16, String> {
    let l = TcpListener::bind(("127.0.0.1", 0)).map_err(|e| e.to_string())?;
    Ok(l.local_addr().map_err(|e| e.to_string())?.port())
}

fn which(name: &str) -> Option<String> {
    let out = Command::new("sh").arg("-c").arg(format!("command -v {name}")).output().ok()?;
    let p = String::from_utf8_lossy(&out.stdout).trim().to_string();
    (!p.is_empty()).then_some(p)
}

pub(crate) fn start_driver() -> Result<(Driver, u16), String> {
    let exe = which("chromedriver").ok_or("chromedriver is not installed: run `bash .ci/install.sh`")?;
    let port = free_port()?;
    let child = Command::new(exe)
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| format!("could not start chromedriver: {e}"))?;
    let driver = Driver(child);
    let start = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        if start.elapsed() > Duration::from_secs(20) {
            return Err("chromedriver did not start listening within 20 s".into());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    Ok((driver, port))
}

/// Idle, and drawn from the latest model: the scenario the page shows is the one in the URL
/// (the URL changes in the same update as "busy"; the page is drawn a moment later).
const READY: &str = "const m = document.querySelector('.courtesy'); const t = document.getElementById('scenario-text'); \
    return !!m && !!t && m.dataset.busy === 'false' && t.value === decodeURIComponent(location.hash.slice(1));";
pub(crate) const SET_VALUE: &str = "const e = document.querySelector(arguments[0]); if (!e) return false; \
    e.value = arguments[1]; e.dispatchEvent(new Event('change', { bubbles: true })); return true;";
pub(crate) const TIMES: &str = "const steps = p => [...document.querySelectorAll(`.policy[data-policy=${p}] li.step`)] \
    .sort((a, b) => a.dataset.step - b.dataset.step); \
    return { courteous: steps('courteous').map(l => Number(l.dataset.ms)), step: steps('courteous').map(l => Number(l.dataset.stepMs)) };";
const COSTS: &str = "return [...document.querySelectorAll('.policy')].map(p => ({ policy: p.dataset.policy, \
    total: Number(p.querySelector('.total span').dataset.cost), \
    steps: [...p.querySelectorAll('li.step')].map(l => [Number(l.dataset.step), Number(l.dataset.cost)]) }));";

/// The page's controls (what the keyboard reaches) that have no accessible name: no text, no
/// `aria-label`, no `<label>` around or for them.
const UNNAMED: &str = "const words = l => { if (!l) return ''; const c = l.cloneNode(true); \
      c.querySelectorAll('select, input, textarea').forEach(x => x.remove()); return c.textContent.trim(); }; \
    return [...document.querySelectorAll('button, select, input, textarea, [tabindex]')] \
    .filter(e => !((e.getAttribute('aria-label') || '').trim() || (e.tagName === 'BUTTON' && e.textContent.trim()) \
      || words(e.closest('label')) || (e.id && words(document.querySelector(`label[for=\"${e.id}\"]`))) \
      || (e.tagName === 'TR' && e.textContent.trim()) || (e.title || '').trim())) \
    .slice(0, 8).map(e => e.outerHTML.slice(0, 80));";

/// Checks that every control on the page has an accessible name.
pub(crate) fn all_named(b: &Browser, what: &str) -> Result<(), String> {
    let unnamed = b.eval(UNNAMED, json!([]))?;
    check(unnamed == json!([]), format!("{what}: controls without an accessible name: {unnamed}"))
}

/// The map's labels (fixtures' names, objects, robots, rooms' names) that overlap another or
/// cross a wall (lie in no room whole), by their boxes as Chromium drew them.
const LABELS: &str = "const rooms = [...document.querySelectorAll('#map .room rect')].map(r => r.getBoundingClientRect()); \
    const labels = [...document.querySelectorAll('#map text.label, #map text.room-name, #map g.glyph')] \
      .map(t => ({ t: t.dataset.glyph ? 'glyph of ' + t.dataset.glyph : t.textContent.trim(), r: t.getBoundingClientRect() })); \
    const inside = (a, b) => a.left >= b.left - 0.5 && a.right <= b.right + 0.5 && a.top >= b.top - 0.5 && a.bottom <= b.bottom + 0.5; \
    const apart = (a, b) => Math.min(a.right, b.right) - Math.max(a.left, b.left) <= 0.5 || Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) <= 0.5; \
    const overlapping = []; \
    for (let i = 0; i < labels.length; i++) for (let j = i + 1; j < labels.length; j++) \
      if (!apart(labels[i].r, labels[j].r)) overlapping.push(labels[i].t + ' / ' + labels[j].t); \
    return { labels: labels.length, crossing: labels.filter(l => !rooms.some(r => inside(l.r, r))).map(l => l.t), overlapping };";

/// The map's objects drawn by class: objects listed, glyphs drawn, and the glyphs without a
/// class or not just before their object's name (overlapping it, off its line, or more than
/// a line's height to its left).
const GLYPHS: &str = "const out = { objects: 0, glyphs: 0, classless: [], astray: [] }; \
    for (const t of document.querySelectorAll('#map text.object')) { out.objects += 1; \
      const g = t.previousElementSibling; if (!g || !g.classList.contains('glyph')) continue; out.glyphs += 1; \
      const icon = g.querySelector('.icon'); if (!icon || !icon.dataset.class) out.classless.push(t.dataset.object); \
      const a = g.getBoundingClientRect(), b = t.getBoundingClientRect(); \
      if (a.right > b.left + 0.5 || b.left - a.right > b.height || a.bottom < b.top || a.top > b.bottom) out.astray.push(t.dataset.object); } \
    return out;";

/// Checks that no label on the map overlaps another or crosses a wall; returns how many there are.
fn labels_clear(b: &Browser, what: &str) -> Result<u64, String> {
    let v = b.eval(LABELS, json!([]))?;
    check(
        v["crossing"] == json!([]) && v["overlapping"] == json!([]),
        format!("{what}: labels crossing a wall {}, overlapping {}", v["crossing"], v["overlapping"]),
    )?;
    let g = b.eval(GLYPHS, json!([]))?;
    check(
        g["objects"] == g["glyphs"] && g["classless"] == json!([]) && g["astray"] == json!([]),
        format!("{what}: objects not drawn by class beside their names: {g}"),
    )?;
    Ok(v["labels"].as_u64().unwrap_or(0))
}

fn hash(b: &Browser) -> Result<String, String> {
    Ok(b.eval("return decodeURIComponent(location.hash.slice(1));", json!([]))?
        .as_str()
        .unwrap_or("")
        .to_string())
}

pub(crate) fn text(b: &Browser, css: &str) -> Result<String, String> {
    let v = b.eval(
        "const e = document.querySelector(arguments[0]); return e ? e.textContent : null;",
        json!([css]),
    )?;
    v.as_str().map(str::to_string).ok_or_else(|| format!("no `{css}` on the page"))
}

/// Waits until the text of `css` contains `needle`; returns the text.
pub(crate) fn wait_text(b: &Browser, css: &str, needle: &str) -> Result<String, String> {
    let script =
        "const e = document.querySelector(arguments[0]); return !!e && e.textContent.includes(arguments[1]);";
    let start = Instant::now();
    loop {
        if b.eval(script, json!([css, needle]))? == json!(true) {
            return text(b, css);
        }
        if start.elapsed() > Duration::from_secs(20) {
            let now = text(b, css).unwrap_or_else(|e| e);
            return Err(format!("`{css}` never said `{needle}`; it says `{now}`"));
        }
        std::thread::sleep(Duration::from_millis(40));
    }
}

pub(crate) fn check(cond: bool, what: impl Into<String>) -> Result<(), String> {
    if cond {
        Ok(())
    } else {
        Err(what.into())
    }
}

/// Waits for the page to be idle with `n` steps shown; returns (step ms, courteous ms) shown.
pub(crate) fn wait_steps(b: &Browser, n: u64) -> Result<(f64, f64), String> {
    let script = format!("return (() => {{ {READY} }})() && Number(document.querySelector('.courtesy').dataset.steps) === {n};");
    b.wait_for(&format!("{n} steps"), &script, STEP_TIMEOUT).map_err(|e| {
        let notice = text(b, "#notice").unwrap_or_default();
        let shown = b
            .eval("return document.querySelector('.courtesy').dataset.steps;", json!([]))
            .unwrap_or_default();
        format!("{e} (the page shows {shown} steps; notice: `{notice}`)")
    })?;
    let v = b.eval(
        "const e = document.getElementById('step-ms'); return e ? [Number(e.dataset.ms), Number(e.dataset.courteousMs)] : null;",
        json!([]),
    )?;
    Ok((v[0].as_f64().unwrap_or(f64::NAN), v[1].as_f64().unwrap_or(f64::NAN)))
}

/// Waits until `condition` (JavaScript) holds of the link and the page is idle and drawn from it
/// (a change event's update may run after the script that dispatched it has returned).
fn wait_link(b: &Browser, what: &str, condition: &str) -> Result<(), String> {
    let script = format!("return ({condition}) && (() => {{ {READY} }})();");
    b.wait_for(what, &script, STEP_TIMEOUT).map(|_| ())
}

pub(crate) fn wait_ready(b: &Browser) -> Result<(), String> {
    b.wait_for("the page to be idle", READY, STEP_TIMEOUT).map(|_| ())
}

/// How to run the CLI: a binary already built (`--cli`; the test script passes the one
/// `cargo test` built, so that no second build with other features is made), or `cargo run`.
pub struct Cli {
    /// The workspace root.
    pub root: PathBuf,
    /// The `courtesy` binary, if given.
    pub binary: Option<PathBuf>,
}

/// Runs the CLI with `args` from the workspace root.
pub(crate) fn cli_output(cli: &Cli, args: &[&str]) -> Result<std::process::Output, String> {
    match &cli.binary {
        Some(exe) => Command::new(exe).current_dir(&cli.root).args(args).output(),
        None => Command::new(env!("CARGO"))
            .current_dir(&cli.root)
            .args(["run", "--quiet", "--package", "courtesy", "--"])
            .args(args)
            .output(),
    }
    .map_err(|e| format!("could not run the CLI: {e}"))
}

/// The CLI's `simulate --scenario … --json` answer, its searches one after another as the
/// page's are, so that its planning times compare with the page's.
fn cli_json(cli: &Cli, scenario: &str) -> Result<Value, String> {
    let out = cli_output(cli, &["simulate", "--scenario", scenario, "--json", "--step-threads", "1"])?;
    check(
        out.status.success(),
        format!("the CLI failed on `{scenario}`: {}", String::from_utf8_lossy(&out.stderr)),
    )?;
    serde_json::from_slice(&out.stdout).map_err(|e| format!("the CLI's JSON: {e}"))
}

/// The CLI's per-step costs for `scenario`, one list per policy.
fn cli_costs(cli: &Cli, scenario: &str) -> Result<Vec<Vec<f64>>, String> {
    cli_times(cli, scenario).map(|(c, _)| c)
}

/// The CLI's per-step costs (one list per policy) and its courteous planning times.
fn cli_times(cli: &Cli, scenario: &str) -> Result<(Vec<Vec<f64>>, Vec<f64>), String> {
    let v = cli_json(cli, scenario)?;
    let steps = v["steps"].as_array().ok_or("the CLI's JSON has no steps")?;
    let ms = steps.iter().map(|s| s[2]["planner_ms"].as_f64().unwrap_or(f64::NAN)).collect();
    Ok((costs_of(&v), ms))
}

/// The per-step costs, one list per policy, in the CLI's replay JSON `v`.
fn costs_of(v: &Value) -> Vec<Vec<f64>> {
    let steps = v["steps"].as_array().map_or(&[][..], Vec::as_slice);
    (0..3).map(|p| steps.iter().map(|s| s[p]["cost"].as_f64().unwrap_or(f64::NAN)).collect()).collect()
}

/// The median of `v` (one definition for every report: the core's).
pub(crate) fn median(v: &[f64]) -> f64 {
    courtesy_core::run::statistics::median(v.to_vec())
}

pub(crate) fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NAN, f64::max)
}

/// The page's per-step costs, one list per policy in step order, and its totals.
fn page_costs(b: &Browser) -> Result<(Vec<Vec<f64>>, Vec<f64>), String> {
    let v = b.eval(COSTS, json!([]))?;
    let cols = v.as_array().ok_or("no policy columns")?;
    check(cols.len() == 3, format!("{} policy columns, not 3", cols.len()))?;
    let mut per = Vec::new();
    let mut totals = Vec::new();
    for c in cols {
        let mut steps: Vec<(u64, f64)> = c["steps"]
            .as_array()
            .map(|s| {
                s.iter().map(|x| (x[0].as_u64().unwrap_or(0), x[1].as_f64().unwrap_or(f64::NAN))).collect()
            })
            .unwrap_or_default();
        steps.sort_by_key(|s| s.0);
        per.push(steps.into_iter().map(|s| s.1).collect());
        totals.push(c["total"].as_f64().unwrap_or(f64::NAN));
    }
    Ok((per, totals))
}

fn same_costs(page: &[Vec<f64>], cli: &[Vec<f64>]) -> Result<(), String> {
    for (p, (a, b)) in page.iter().zip(cli).enumerate() {
        check(
            a.len() == b.len(),
            format!("policy {p}: the page shows {} steps, the CLI planned {}", a.len(), b.len()),
        )?;
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            // The page shows tenths of a second.
            check((x - y).abs() < 0.051, format!("policy {p}, step {}: page {x} s, CLI {y} s", i + 1))?;
        }
    }
    Ok(())
}

pub(crate) fn save(shots: &Path, name: &str, png: Vec<u8>) -> Result<(), String> {
    std::fs::create_dir_all(shots).map_err(|e| e.to_string())?;
    let p = shots.join(name);
    std::fs::write(&p, png).map_err(|e| format!("{}: {e}", p.display()))?;
    eprintln!("e2e: saved {}", p.display());
    Ok(())
}

/// The machine's Chromium.
pub(crate) fn chromium() -> Result<String, String> {
    which("chromium")
        .or_else(|| which("chromium-browser"))
        .ok_or_else(|| "chromium is not installed: run `bash .ci/install.sh`".to_string())
}

/// Runs the scenario; prints and saves the report.
pub fn run(cli: &Cli, dist: &Path, shots: &Path) -> Result<(), String> {
    let chromium = chromium()?;
    // The CLI first, so that its build does not count against the page's timings.
    eprintln!("e2e: building the CLI");
    cli_costs(cli, "w=restaurant&s=1&r=cook")?;
    let port = serve::start(dist, 0)?;
    let base = format!("http://127.0.0.1:{port}/");
    let (_driver, dport) = start_driver()?;
    let b = Browser::open(dport, &chromium, 1400, 1300)?;
    let result = scenario(cli, &b, &base, shots);
    b.close();
    let mut report = result?;
    // One load is one draw of a noisy machine: the time to interactive again, over more.
    let loads = cold_loads(dport, &chromium, &base)?;
    report["cold_loads"] = loads;
    let text = serde_json::to_string_pretty(&report).expect("json");
    println!("{text}");
    std::fs::create_dir_all(shots).map_err(|e| e.to_string())?;
    std::fs::write(shots.join("report.json"), text + "\n").map_err(|e| e.to_string())?;
    eprintln!("e2e: passed");
    Ok(())
}

/// The page's timing marks, in the order of [`MARKS`], with what each says.
pub(crate) const MARKS: [(&str, &str); 4] = [
    ("courtesy-wasm", "its module loaded"),
    ("courtesy-rendered", "itself drawn"),
    ("courtesy-interactive", "itself interactive"),
    ("courtesy-loaded", "its first lesson planned"),
];

/// When the page set each of [`MARKS`], in ms; an error names a mark it never set.
pub(crate) fn marks(b: &Browser) -> Result<[f64; 4], String> {
    let names: Vec<&str> = MARKS.iter().map(|(name, _)| *name).collect();
    let v = b.eval(
        "return arguments[0].map(n => { const m = performance.getEntriesByName(n)[0]; return m ? m.startTime : null; });",
        json!([names]),
    )?;
    let v: Vec<Option<f64>> = serde_json::from_value(v).map_err(|e| format!("the page's marks: {e}"))?;
    let mut out = [0.0; 4];
    for (i, (at, (_, said))) in v.iter().zip(MARKS).enumerate() {
        out[i] = at.ok_or_else(|| format!("the page never marked {said}"))?;
    }
    Ok(out)
}

/// How many more times the page is loaded for its timings, each in a fresh browser (its own
/// empty profile, so nothing is cached).
const COLD_LOADS: usize = 5;

/// The page's marks (module loaded, drawn, interactive, first lesson planned, in ms) on each of
/// [`COLD_LOADS`] loads in a fresh browser, and their medians and ranges.
fn cold_loads(port: u16, chromium: &str, base: &str) -> Result<Value, String> {
    let mut runs: Vec<[f64; 4]> = Vec::new();
    for _ in 0..COLD_LOADS {
        let b = Browser::open(port, chromium, 1400, 1300)?;
        let marked = b.goto(base).and_then(|()| wait_ready(&b)).and_then(|()| marks(&b));
        b.close();
        runs.push(marked.map_err(|e| format!("a fresh load: {e}"))?);
    }
    let names: Vec<&str> = MARKS.iter().map(|(name, _)| *name).collect();
    let mut summary = serde_json::Map::new();
    for (i, name) in names.iter().enumerate() {
        let v: Vec<f64> = runs.iter().map(|r| r[i]).collect();
        let (lo, hi) = (v.iter().copied().fold(f64::INFINITY, f64::min), max(&v));
        summary.insert(name.to_string(), json!({ "median_ms": median(&v), "min_ms": lo, "max_ms": hi }));
    }
    let m = |name: &str| summary[name]["median_ms"].as_f64().unwrap_or(f64::NAN);
    eprintln!(
        "e2e: {COLD_LOADS} fresh loads, medians: module loaded {:.0} ms, drawn {:.0} ms, interactive {:.0} ms \
         (range {:.0}–{:.0}), the first lesson planned {:.0} ms",
        m("courtesy-wasm"),
        m("courtesy-rendered"),
        m("courtesy-interactive"),
        summary["courtesy-interactive"]["min_ms"].as_f64().unwrap_or(f64::NAN),
        summary["courtesy-interactive"]["max_ms"].as_f64().unwrap_or(f64::NAN),
        m("courtesy-loaded"),
    );
    Ok(json!({ "loads": runs, "marks": names, "summary": summary }))
}

fn scenario(cli: &Cli, b: &Browser, base: &str, shots: &Path) -> Result<Value, String> {
    // Load: the first lesson (a restaurant with the cook and the server, its step replayed).
    let clock = Instant::now();
    b.goto(base)?;
    wait_ready(b)?;
    let seen_ms = clock.elapsed().as_secs_f64() * 1e3;
    let [wasm_ms, rendered_ms, interactive_ms, loaded_ms] = marks(b)?;
    eprintln!("e2e: module loaded after {wasm_ms:.0} ms, drawn after {rendered_ms:.0} ms, interactive (the worker has the world) after {interactive_ms:.0} ms, the first lesson planned after {loaded_ms:.0} ms (seen by the driver after {seen_ms:.0} ms)");
    let lessons = lessons(cli, b)?;

    // The default restaurant with all three robots, where the user builds a kitchen.
    b.goto(&format!("{base}#w=restaurant&s=1"))?;
    b.eval("location.reload(); return true;", json!([]))?;
    wait_ready(b)?;
    let fixtures = b.eval("return document.querySelectorAll('#map [data-fixture]').length;", json!([]))?;
    check(fixtures.as_u64().unwrap_or(0) >= 8, format!("the map shows {fixtures} fixtures"))?;

    // Keyboard: select a fixture by clicking, move it with the arrow keys.
    b.click("[data-fixture=\"counter\"] rect")?;
    wait_text(b, "#selection", "counter")?;
    all_named(b, "a fixture selected")?;
    b.keys("#map", "\u{E014}\u{E014}")?; // → →
    wait_ready(b)?;
    let h = hash(b)?;
    check(
        h.matches("mvf:counter:").count() == 2,
        format!("two arrow keys did not move the counter twice: #{h}"),
    )?;

    // Mouse: drag the counter a little further in.
    let id = b.find("[data-fixture=\"counter\"] rect")?;
    drag(b, &id, 30, 10)?;
    wait_ready(b)?;
    let edits = hash(b)?.matches("mvf:counter:").count();
    let said = text(b, "#notice").unwrap_or_default();
    check(
        edits == 3,
        format!("the drag did not move the counter ({edits} moves in the link; notice: `{said}`)"),
    )?;

    // An object's state: select the first one on the map, mark it dirty (or clean).
    b.click("#map [data-object]")?;
    wait_text(b, "#selection", "a ")?;
    all_named(b, "an object selected")?;
    b.click("#selection input[type=checkbox]")?;
    wait_ready(b)?;
    check(hash(b)?.contains("set:"), "ticking a state did not change the object")?;

    // An invalid edit is explained in place, and the page goes on.
    b.click("[data-fixture=\"stove\"] rect")?;
    wait_text(b, "#selection", "stove")?;
    b.click("#remove-selected")?;
    wait_text(b, "#notice", "stove")?;
    b.click("#notice .dismiss")?;

    // Robots: any subset; back to all three.
    // A robot selected on the map: what it reaches is outlined and listed.
    b.click("#map [data-robot=\"cleaner\"]")?;
    wait_text(b, "#selection", "Reaches")?;
    all_named(b, "a robot selected")?;
    let outlined = b.eval("return document.querySelectorAll('#map rect.reach').length;", json!([]))?;
    check(outlined.as_u64().unwrap_or(0) >= 1, "selecting the cleaner outlined nothing it reaches")?;
    b.keys("#map", "\u{E00C}")?; // Esc deselects

    b.click("#robot-cleaner")?;
    wait_ready(b)?;
    check(hash(b)?.contains("r=cook.server&"), "unticking the cleaner did not remove it")?;
    b.click("#robot-cleaner")?;
    wait_ready(b)?;
    // A free robot: in the link, out of the next task's robots, and back.
    b.click("#free-cleaner")?;
    wait_ready(b)?;
    check(hash(b)?.ends_with("&free=cleaner"), format!("making the cleaner free: #{}", hash(b)?))?;
    let robots =
        b.eval("return [...document.querySelectorAll('#next-robot option')].map(o => o.value);", json!([]))?;
    check(
        robots == json!(["cook", "server"]),
        format!("with the cleaner free the next task's robots are {robots}"),
    )?;
    b.click("#free-cleaner")?;
    wait_ready(b)?;
    check(!hash(b)?.contains("free="), "the cleaner stayed free")?;
    let scenario_before = hash(b)?;

    // Steps: a chosen task, two random ones, then "Run 2".
    let mut timings = Vec::new();
    b.eval(SET_VALUE, json!(["#next-robot", "server"]))?;
    b.eval(SET_VALUE, json!(["#next-task", "3"]))?;
    b.click("#step")?;
    timings.push(wait_steps(b, 1)?);
    b.click("#step-random")?;
    timings.push(wait_steps(b, 2)?);
    b.click("#step-random")?;
    timings.push(wait_steps(b, 3)?);
    b.eval(SET_VALUE, json!(["#run-count", "2"]))?;
    b.click("#run-n")?;
    timings.push(wait_steps(b, 5)?);
    eprintln!("e2e: step ms (whole step, courteous): {timings:?}");

    // Every cost shown is the CLI's for the scenario in the link.
    let link = hash(b)?;
    check(
        link.starts_with(&scenario_before) && link.matches(';').count() >= 4,
        format!("the link lost its tasks: #{link}"),
    )?;
    let (page, totals) = page_costs(b)?;
    let cli_steps = cli_costs(cli, &link)?;
    same_costs(&page, &cli_steps)?;
    for (p, t) in totals.iter().enumerate() {
        let sum: f64 = cli_steps[p].iter().sum();
        check((t - sum).abs() < 0.051, format!("policy {p}: total shown {t}, CLI {sum:.1}"))?;
    }
    save(shots, "screenshot.png", b.screenshot()?)?;
    let labels = labels_clear(b, "the restaurant after five steps")?;
    for p in ["myopic", "selfish"] {
        b.click(&format!("#view-{p}"))?;
        wait_text(b, "#map-caption", &format!("{p}'s world after step 5"))?;
        labels_clear(b, &format!("{p}'s world after five steps"))?;
    }
    b.click("#view-courteous")?;
    wait_text(b, "#map-caption", "courteous's world after step 5")?;

    // "Why this plan": hovering a candidate shows its terminal state on the map.
    let rows = b.eval("return document.querySelectorAll('#why tr[data-candidate]').length;", json!([]))?;
    check(rows.as_u64().unwrap_or(0) >= 1, "no courteous candidates in \"why this plan\"")?;
    let chosen = b.eval("return document.querySelectorAll('#why tr.chosen').length;", json!([]))?;
    check(chosen == json!(1), format!("{chosen} candidates marked chosen"))?;
    let row = b.find("#why tr[data-candidate=\"0\"]")?;
    hover(b, &row)?;
    wait_text(b, "#map-caption", "candidate 1")?;
    b.eval("document.getElementById('why').scrollIntoView(); return true;", json!([]))?;
    save(shots, "screenshot-why.png", b.screenshot()?)?;

    // Undo, then the link replays in a fresh page.
    b.click("#undo")?;
    wait_steps(b, 4)?;
    let link4 = hash(b)?;
    b.goto(&format!("{base}#{link4}"))?;
    b.eval("location.reload(); return true;", json!([]))?;
    wait_steps(b, 4)?;
    let (replayed, _) = page_costs(b)?;
    let cli4: Vec<Vec<f64>> = cli_steps.iter().map(|c| c[..4].to_vec()).collect();
    same_costs(&replayed, &cli4)?;

    // A link that does not read is explained and the default loaded.
    b.goto(&format!("{base}#w=castle&s=1"))?;
    b.eval("location.reload(); return true;", json!([]))?;
    wait_ready(b)?;
    wait_text(b, "#notice", "not loaded")?;
    let first_lesson = lessons.first().and_then(|l| l["scenario"].as_str()).unwrap_or_default().to_string();
    check(hash(b)? == first_lesson, format!("the default is not the first lesson: #{}", hash(b)?))?;

    // The estimator: learned by default; the exact oracle is a switch, and the link says so.
    b.goto(&format!("{base}#w=restaurant&s=1"))?;
    b.eval("location.reload(); return true;", json!([]))?;
    wait_ready(b)?;
    check(!hash(b)?.contains("est="), "the default link names an estimator")?;
    b.eval(SET_VALUE, json!(["#estimator", "oracle"]))?;
    wait_link(b, "the oracle in the link", "location.hash.endsWith('&est=oracle')")?;
    b.eval(SET_VALUE, json!(["#next-robot", "cook"]))?;
    b.eval(SET_VALUE, json!(["#next-task", "1"]))?;
    b.click("#step")?;
    wait_steps(b, 1)?;
    let oracle_link = hash(b)?;
    let (oracle_page, _) = page_costs(b)?;
    same_costs(&oracle_page, &cli_costs(cli, &oracle_link)?)?;
    b.eval(SET_VALUE, json!(["#estimator", "learned"]))?;
    wait_link(b, "the link without the oracle", "!location.hash.includes('est=')")?;
    wait_steps(b, 1)?;
    b.click("#undo")?;
    wait_steps(b, 0)?;

    // Timing: ten random steps of the default restaurant, three robots, against the CLI's
    // native planner on the same scenario in this same run.
    b.eval(SET_VALUE, json!(["#run-count", "10"]))?;
    b.click("#run-n")?;
    wait_steps(b, 10)?;
    let timed = b.eval(TIMES, json!([]))?;
    let timed_link = hash(b)?;
    let native = cli_times(cli, &timed_link)?;
    let (page10, _) = page_costs(b)?;
    same_costs(&page10, &native.0)?;
    let wasm_courteous: Vec<f64> = timed["courteous"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default();
    let wasm_step: Vec<f64> =
        timed["step"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
    let native_courteous = &native.1;
    let sum = |v: &[f64]| v.iter().sum::<f64>();
    let ratio = sum(&wasm_courteous) / sum(native_courteous).max(1e-9);
    eprintln!(
        "e2e: 10 steps of the default restaurant: courteous in Chromium median {:.0} ms, max {:.0} ms (native median {:.0} ms; Chromium/native time {ratio:.2}); whole step median {:.0} ms, max {:.0} ms",
        median(&wasm_courteous), max(&wasm_courteous), median(native_courteous), median(&wasm_step), max(&wasm_step)
    );

    let widths = widths(b, base, shots)?;
    let playground = crate::e2e_playground::run(cli, b, base, shots)?;

    Ok(json!({
        "playground": playground,
        "widths": widths,
        "labels_after_five_steps": labels,
        "timed_scenario": timed_link,
        "courteous_ms_chromium": wasm_courteous,
        "courteous_ms_native": native_courteous,
        "step_ms_chromium": wasm_step,
        "chromium_over_native_courteous_time": ratio,
        "interactive_ms": interactive_ms,
        "drawn_ms": rendered_ms,
        "module_loaded_ms": wasm_ms,
        "first_lesson_planned_ms": loaded_ms,
        "lessons": lessons,
        "driver_saw_ready_ms": seen_ms,
        "steps": timings.iter().map(|(s, c)| json!({ "step_ms": s, "courteous_ms": c })).collect::<Vec<_>>(),
        "scenario": link,
        "totals": totals,
    }))
}

/// The Lessons menu: the page opens on the first lesson; each lesson, chosen from the menu,
/// steps to its moment and says that what it narrates happened (the page judges it in wasm),
/// with its costs the CLI's for the same link. Returns what each showed.
fn lessons(cli: &Cli, b: &Browser) -> Result<Vec<Value>, String> {
    let count = b.eval(
        "return document.querySelectorAll('#lessons option[value]:not([value=\"\"])').length;",
        json!([]),
    )?;
    let count = count.as_u64().unwrap_or(0);
    check(count >= 6, format!("the Lessons menu offers {count} lessons"))?;
    let shown = "const l = document.getElementById('lesson'); const o = l && l.querySelector('.outcome'); \
        return l ? { id: l.dataset.lesson, holds: l.dataset.holds, text: o ? o.textContent : '', \
        focus: document.querySelectorAll('#map .object.lesson-focus').length, \
        steps: Number(document.querySelector('.courtesy').dataset.steps) } : null;";
    let first = b.eval(shown, json!([]))?;
    check(first["steps"].as_u64() == Some(1), format!("the page did not open on a lesson's step: {first}"))?;
    let mut out = Vec::new();
    for i in 0..count {
        if i > 0 {
            let before = hash(b)?;
            b.eval(SET_VALUE, json!(["#lessons", i.to_string()]))?;
            let before = serde_json::to_string(&before).expect("a string");
            let script = format!("return (() => {{ {READY} }})() && decodeURIComponent(location.hash.slice(1)) !== {before} && \
                document.getElementById('lesson').dataset.holds !== '';");
            b.wait_for(&format!("lesson {}", i + 1), &script, STEP_TIMEOUT)?;
        }
        let v = b.eval(shown, json!([]))?;
        let link = hash(b)?;
        check(
            v["holds"] == json!("true"),
            format!("lesson {} ({}) did not show what it narrates: {}", i + 1, v["id"], v["text"]),
        )?;
        check(
            v["focus"].as_u64().unwrap_or(0) >= 1,
            format!("lesson {}: nothing highlighted on the map", i + 1),
        )?;
        let (page, _) = page_costs(b)?;
        let native = cli_json(cli, &link)?;
        same_costs(&page, &costs_of(&native))?;
        same_interludes(b, &native, &link, &format!("lesson {}", i + 1))?;
        let labels = labels_clear(b, &format!("lesson {}", i + 1))?;
        eprintln!(
            "e2e: lesson {} ({}) holds: {}; its map's {labels} labels are clear",
            i + 1,
            v["id"],
            v["text"]
        );
        out.push(json!({ "lesson": v["id"], "scenario": link, "steps": v["steps"] }));
    }
    Ok(out)
}

/// What a free robot did between tasks (the courteous column's interludes: step, cost and plan)
/// is what the CLI's replay of the same link (`cli`, its JSON) did; and only the courteous world
/// has any.
fn same_interludes(b: &Browser, cli: &Value, link: &str, what: &str) -> Result<(), String> {
    let page = b.eval(
        "return ['myopic', 'selfish', 'courteous'].map(p => Array.from(document.querySelectorAll( \
            `.policy[data-policy=\"${p}\"] .interlude`)).map(e => [Number(e.dataset.step), Number(e.dataset.cost), \
            Array.from(e.querySelectorAll('.plan li')).map(l => l.textContent)]).sort((x, y) => x[0] - y[0]));",
        json!([]),
    )?;
    let page: Vec<Vec<(u64, f64, Vec<String>)>> =
        serde_json::from_value(page).map_err(|e| format!("{what}: interludes: {e}"))?;
    check(
        page[0].is_empty() && page[1].is_empty(),
        format!("{what}: the free robot acted outside the courteous world: {page:?}"),
    )?;
    let native: Vec<(u64, f64, Vec<String>)> = cli["interludes"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|i| {
                    let plan = i["plan"]
                        .as_array()
                        .map(|p| p.iter().filter_map(|s| s.as_str().map(str::to_string)).collect());
                    (
                        i["step"].as_u64().unwrap_or(0),
                        i["cost"].as_f64().unwrap_or(f64::NAN),
                        plan.unwrap_or_default(),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let free = link.contains("&free=");
    check(free || native.is_empty(), format!("{what}: the CLI reports interludes without a free robot"))?;
    check(!free || !native.is_empty(), format!("{what}: the free robot never acted"))?;
    check(page[2].len() == native.len(), format!("{what}: interludes: page {:?}, CLI {native:?}", page[2]))?;
    for (p, c) in page[2].iter().zip(&native) {
        // The page shows tenths of a second.
        check(
            p.0 == c.0 && (p.1 - c.1).abs() < 0.051 && p.2 == c.2,
            format!("{what}: interlude after step {}: page {p:?}, CLI {c:?}", c.0),
        )?;
    }
    Ok(())
}

/// From a laptop's width down to a phone's, the first lesson's page never scrolls sideways:
/// what is wider than the window (a table) scrolls inside its own panel. Returns the widths
/// checked with the page's width at each.
fn widths(b: &Browser, base: &str, shots: &Path) -> Result<Vec<Value>, String> {
    let mut out = Vec::new();
    for width in [1024, 760, 420] {
        b.resize(width, 900)?;
        // A full load (the URL loses its fragment), over before `goto` returns.
        b.goto(base)?;
        wait_ready(b)?;
        let v = b.eval(
            "return { inner: window.innerWidth, page: document.documentElement.scrollWidth, \
             wide: [...document.querySelectorAll('body *')].filter(e => e.getBoundingClientRect().right > window.innerWidth + 1 \
               && !e.closest('.scrolls')).slice(0, 5).map(e => e.tagName + (e.id ? '#' + e.id : '') + '.' + e.className) };",
            json!([]),
        )?;
        let (inner, page) = (v["inner"].as_f64().unwrap_or(0.0), v["page"].as_f64().unwrap_or(f64::INFINITY));
        check(
            page <= inner + 1.0,
            format!(
                "at {width} px the page is {page} px wide (window {inner} px): too wide are {}",
                v["wide"]
            ),
        )?;
        if width == 420 {
            save(shots, "screenshot-narrow.png", b.screenshot()?)?;
        }
        all_named(b, &format!("the first lesson at {width} px"))?;
        out.push(json!({ "window": width, "inner": inner, "page": page }));
    }
    Ok(out)
}

fn pointer(b: &Browser, actions: Value) -> Result<(), String> {
    let body = json!({ "actions": [{ "type": "pointer", "id": "mouse", "parameters": { "pointerType": "mouse" }, "actions": actions }] });
    b.actions(body)
}

fn origin(id: &str) -> Value {
    json!({ "element-6066-11e4-a52e-4f735466cecf": id })
}

/// Drags element `id` by (dx, dy) CSS pixels.
fn drag(b: &Browser, id: &str, dx: i64, dy: i64) -> Result<(), String> {
    pointer(
        b,
        json!([
            { "type": "pointerMove", "origin": origin(id), "x": 0, "y": 0, "duration": 0 },
            { "type": "pointerDown", "button": 0 },
            { "type": "pointerMove", "origin": "pointer", "x": dx / 2, "y": dy / 2, "duration": 100 },
            { "type": "pointerMove", "origin": "pointer", "x": dx - dx / 2, "y": dy - dy / 2, "duration": 100 },
            { "type": "pointerUp", "button": 0 }
        ]),
    )
}

/// Moves the pointer over element `id`.
fn hover(b: &Browser, id: &str) -> Result<(), String> {
    pointer(b, json!([{ "type": "pointerMove", "origin": origin(id), "x": 0, "y": 0, "duration": 0 }]))
}
