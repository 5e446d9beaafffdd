//! `cargo xtask loads DIR [DIR ...]`: the page's load timings from fresh browsers, several
//! builds of the site side by side. Each built site is served on its own port; each round
//! loads every site once, in turn, each time in a new headless Chromium with an empty profile,
//! so that the machine's load drifts over all of them alike, and reads the page's marks
//! (module loaded, page drawn, interactive, first lesson planned). With `--steps N` the same
//! fresh page then opens the default restaurant (three robots) and runs N random steps, and
//! the courteous planning time of those steps is read too. Medians and ranges per site, and
//! each site's figures against the first's in the same round (the median of those ratios),
//! are what compare; one load says little on a shared machine.

use crate::e2e::{
    chromium, marks, max, median, start_driver, wait_ready, wait_steps, MARKS, SET_VALUE, TIMES,
};
use crate::serve;
use crate::webdriver::Browser;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// One load's figures (see [`FIGURES`]): the page's marks, and the courteous planning time of
/// its steps (0 without steps).
type Load = [f64; 5];

/// What each figure of a [`Load`] is.
const FIGURES: [&str; 5] = [MARKS[0].1, MARKS[1].1, MARKS[2].1, MARKS[3].1, "the steps' courteous planning"];

/// Loads each of `sites` `rounds` times, alternating, stepping each fresh page `steps` times,
/// every file answered `latency` late (as from a distant host); prints the summary and returns
/// it.
pub fn run(sites: &[PathBuf], rounds: usize, steps: usize, latency: Duration) -> Result<Value, String> {
    if sites.is_empty() || rounds == 0 {
        return Err(
            "give at least one built site (a `cargo xtask dist` output) and --rounds 1 or more".into()
        );
    }
    for site in sites {
        if !site.join("index.html").is_file() || !site.join("pkg").is_dir() {
            return Err(format!(
                "{}: not a built site (no index.html and pkg/): run `cargo xtask dist`",
                site.display()
            ));
        }
    }
    let chromium = chromium()?;
    let bases: Vec<String> = sites
        .iter()
        .map(|s| serve::start_with_latency(s, 0, latency).map(|port| format!("http://127.0.0.1:{port}/")))
        .collect::<Result<_, _>>()?;
    let (_driver, dport) = start_driver()?;
    let mut loads: Vec<Vec<Load>> = vec![Vec::new(); sites.len()];
    for round in 0..rounds {
        for (i, base) in bases.iter().enumerate() {
            let b = Browser::open(dport, &chromium, 1400, 1300)?;
            let measured = load_and_step(&b, base, steps);
            b.close();
            let m = measured.map_err(|e| format!("{}, round {}: {e}", sites[i].display(), round + 1))?;
            eprintln!(
                "loads: round {}/{rounds}, {}: interactive {:.0} ms",
                round + 1,
                sites[i].display(),
                m[2]
            );
            loads[i].push(m);
        }
    }
    let shown: Vec<usize> = (0..FIGURES.len()).filter(|&k| steps > 0 || k < MARKS.len()).collect();
    for (site, runs) in sites.iter().zip(&loads) {
        let said: Vec<String> = shown
            .iter()
            .map(|&k| {
                let m = median(&runs.iter().map(|r| r[k]).collect::<Vec<_>>());
                let paired: Vec<f64> = runs.iter().zip(&loads[0]).map(|(x, y)| x[k] / y[k]).collect();
                format!("{} {m:.0} ms ({:.2})", FIGURES[k], median(&paired))
            })
            .collect();
        println!(
            "{}: medians over {rounds} fresh loads (in parentheses, the median ratio to the first site's in the same round): {}",
            site.display(),
            said.join(", ")
        );
    }
    let summaries: Vec<Value> = sites.iter().zip(&loads).map(|(site, runs)| summary(site, runs)).collect();
    Ok(json!({ "rounds": rounds, "steps": steps, "figures": FIGURES, "sites": summaries }))
}

/// The page at `base` loaded in `b` and its marks, then `steps` random steps of the default
/// restaurant and their courteous planning time.
fn load_and_step(b: &Browser, base: &str, steps: usize) -> Result<Load, String> {
    b.goto(base)?;
    wait_ready(b)?;
    let [wasm, drawn, interactive, lesson] = marks(b)?;
    let mut courteous = 0.0;
    if steps > 0 {
        b.goto(&format!("{base}#w=restaurant&s=1"))?;
        b.eval("location.reload(); return true;", json!([]))?;
        wait_ready(b)?;
        b.eval(SET_VALUE, json!(["#run-count", steps.to_string()]))?;
        b.click("#run-n")?;
        wait_steps(b, steps as u64)?;
        let timed = b.eval(TIMES, json!([]))?;
        courteous = timed["courteous"].as_array().map_or(0.0, |a| a.iter().filter_map(Value::as_f64).sum());
    }
    Ok([wasm, drawn, interactive, lesson, courteous])
}

fn summary(site: &Path, runs: &[Load]) -> Value {
    let per_figure: Vec<Value> = (0..FIGURES.len())
        .map(|k| {
            let v: Vec<f64> = runs.iter().map(|r| r[k]).collect();
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            json!({ "figure": FIGURES[k], "median_ms": median(&v), "min_ms": lo, "max_ms": max(&v) })
        })
        .collect();
    json!({ "site": site.display().to_string(), "loads": runs, "summary": per_figure })
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    #[test]
    fn a_folder_that_is_not_a_built_site_is_named_before_any_browser_starts() {
        let dir = std::env::temp_dir().join(format!("courtesy-loads-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let err = super::run(std::slice::from_ref(&dir), 1, 0, Duration::ZERO).unwrap_err();
        assert!(err.starts_with(&dir.display().to_string()) && err.contains("not a built site"), "{err}");
        let err = super::run(&[], 1, 0, Duration::ZERO).unwrap_err();
        assert!(err.contains("at least one built site"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
