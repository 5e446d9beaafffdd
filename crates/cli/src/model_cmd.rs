//! `courtesy model`: checks a learned estimator's ONNX file the way the planner will use it —
//! loads it with tract (refusing a model made for another schema, world or robot), compares its
//! outputs with the PyTorch outputs of its parity fixture, and optionally measures throughput
//! on a batch of the fixture's graphs (`models/train/throughput.py` measures onnxruntime on the
//! same batch, for a side-by-side figure).

use crate::load::Failure;
use courtesy_core::anticipatory_cost::learned::{
    model_path, shipped_model, within_parity, RobotModel, PARITY_ABSOLUTE, PARITY_RELATIVE,
};
use courtesy_core::anticipatory_cost::scene_graph::FeatureSchema;
use courtesy_core::WorldKind;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `model`.
#[derive(clap::Args, Debug)]
pub struct ModelArgs {
    /// `restaurant` or `home`.
    #[arg(long)]
    pub world: String,
    /// The robot the model is for, e.g. `cook`.
    #[arg(long)]
    pub robot: String,
    /// The ONNX file (default: the model built into this program).
    pub file: Option<PathBuf>,
    /// The parity fixture (default: `<file without .onnx>.parity.json`, or
    /// `models/<world>/<robot>.parity.json` for the built-in model).
    #[arg(long)]
    pub parity: Option<PathBuf>,
    /// Also time calls on a batch of this many copies of the fixture's first graph (1 to 4096:
    /// a courteous step scores a few hundred candidates at most).
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=4096))]
    pub throughput: Option<usize>,
    /// Seconds of timed calls for `--throughput` (at most an hour).
    #[arg(long, default_value_t = 2.0, value_parser = seconds)]
    pub seconds: f64,
}

/// A parity fixture: padded inputs and PyTorch's outputs.
struct Fixture {
    shape: [usize; 3],
    x: Vec<f32>,
    adj: Vec<f32>,
    mask: Vec<f32>,
    value: Vec<f32>,
}

fn input(e: impl std::fmt::Display) -> Failure {
    Failure::input(e.to_string())
}

fn read_fixture(path: &Path) -> Result<Fixture, Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| input(format!("{}: {e}", path.display())))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| input(format!("{}: not JSON: {e}", path.display())))?;
    let floats = |key: &str| -> Result<Vec<f32>, Failure> {
        v[key]
            .as_array()
            .and_then(|a| a.iter().map(|x| x.as_f64().map(|f| f as f32)).collect::<Option<Vec<_>>>())
            .ok_or_else(|| input(format!("{}: `{key}` is not a list of numbers", path.display())))
    };
    let shape: Vec<usize> = v["shape"]
        .as_array()
        .and_then(|a| a.iter().map(|x| x.as_u64().map(|n| n as usize)).collect())
        .filter(|s: &Vec<usize>| s.len() == 3)
        .ok_or_else(|| input(format!("{}: `shape` is not [batch, nodes, features]", path.display())))?;
    let f = Fixture {
        shape: [shape[0], shape[1], shape[2]],
        x: floats("x")?,
        adj: floats("adj")?,
        mask: floats("mask")?,
        value: floats("value")?,
    };
    let [b, n, w] = f.shape;
    if b == 0 || n == 0 {
        // A fixture with nothing in it would pass having checked nothing.
        return Err(input(format!(
            "{}: shape {:?} holds no graph: a parity fixture needs at least one graph of one node",
            path.display(),
            f.shape
        )));
    }
    let size = |dims: &[usize]| dims.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d));
    let sizes = [size(&[b, n, w]), size(&[b, n, n]), size(&[b, n]), Some(b)];
    let lens = [f.x.len(), f.adj.len(), f.mask.len(), f.value.len()];
    if sizes.iter().zip(lens).any(|(want, got)| *want != Some(got)) {
        return Err(input(format!("{}: tensor sizes do not match shape {:?}", path.display(), f.shape)));
    }
    if let Some(g) = f.mask.chunks(n).position(|m| m.iter().all(|&v| v == 0.0)) {
        return Err(input(format!("{}: graph {g} has no real node (its mask is all 0)", path.display())));
    }
    Ok(f)
}

/// Runs `model`.
pub fn run(args: &ModelArgs) -> Result<(String, i32), Failure> {
    let kind: WorldKind = args.world.parse().map_err(input)?;
    let (bytes, parity_default) = match &args.file {
        Some(f) => {
            let bytes = std::fs::read(f).map_err(|e| input(format!("{}: {e}", f.display())))?;
            let stem = f.to_string_lossy();
            (bytes, PathBuf::from(format!("{}.parity.json", stem.strip_suffix(".onnx").unwrap_or(&stem))))
        }
        None => {
            let bytes = shipped_model(kind, &args.robot).ok_or_else(|| {
                input(format!("no {} model for `{}` is built into this program", kind.name(), args.robot))
            })?;
            let path = model_path(kind, &args.robot);
            (bytes.to_vec(), PathBuf::from(format!("{}.parity.json", path.trim_end_matches(".onnx"))))
        }
    };
    let clock = Instant::now();
    let model = RobotModel::from_bytes(kind, &args.robot, &bytes).map_err(input)?;
    let load_ms = clock.elapsed().as_secs_f64() * 1e3;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "model of {} `{}`: {} bytes, schema version {}, loaded and optimised by tract in {load_ms:.0} ms",
        kind.name(),
        args.robot,
        bytes.len(),
        FeatureSchema::shipped().version
    );
    let parity = args.parity.clone().unwrap_or(parity_default);
    let fixture = read_fixture(&parity)?;
    let [b, n, _] = fixture.shape;
    let got = model.run(b, n, &fixture.x, &fixture.adj, &fixture.mask).map_err(input)?;
    let worst = got.iter().zip(&fixture.value).map(|(a, e)| (a - e).abs()).fold(0.0f32, f32::max);
    let _ = writeln!(
        out,
        "parity ({}): {b} graphs of up to {n} nodes, max |tract - PyTorch| = {worst:.2e} (tolerance {PARITY_ABSOLUTE:.0e} + {PARITY_RELATIVE:.0e} x |PyTorch|)",
        parity.display()
    );
    // f32::max passes over NaN, so a model that answers NaN is caught by `within_parity`, not by `worst`.
    if got.len() != fixture.value.len() || !got.iter().zip(&fixture.value).all(|(g, w)| within_parity(*g, *w))
    {
        return Err(Failure::input(format!(
            "{out}parity failed: tract's outputs {got:?} differ from PyTorch's {:?}",
            fixture.value
        )));
    }
    if let Some(batch) = args.throughput {
        let _ = writeln!(out, "{}", throughput(&model, &fixture, batch, args.seconds)?);
    }
    Ok((out, 0))
}

/// Calls per second on `batch` copies of the fixture's first graph, after three warm-up calls.
fn throughput(model: &RobotModel, f: &Fixture, batch: usize, seconds: f64) -> Result<String, Failure> {
    let [_, n, w] = f.shape;
    let repeat = |v: &[f32], size: usize| -> Vec<f32> { v[..size].repeat(batch) };
    let (x, adj, mask) = (repeat(&f.x, n * w), repeat(&f.adj, n * n), repeat(&f.mask, n));
    let first = Instant::now();
    model.run(batch, n, &x, &adj, &mask).map_err(input)?;
    let first_ms = first.elapsed().as_secs_f64() * 1e3;
    for _ in 0..2 {
        model.run(batch, n, &x, &adj, &mask).map_err(input)?;
    }
    let clock = Instant::now();
    let mut calls = 0u32;
    while clock.elapsed().as_secs_f64() < seconds || calls < 5 {
        model.run(batch, n, &x, &adj, &mask).map_err(input)?;
        calls += 1;
    }
    let per_call = clock.elapsed().as_secs_f64() / f64::from(calls);
    Ok(format!(
        "throughput (tract): batch {batch} of {n} nodes, {calls} calls, {:.3} ms per call, {:.0} graphs/s \
         (the first call, which makes the plan for this size: {first_ms:.1} ms)",
        per_call * 1e3,
        batch as f64 / per_call
    ))
}

fn seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x > 0.0 && x <= 3600.0 => Ok(x),
        _ => Err(format!("`{s}` is not a number of seconds above 0 and at most 3600")),
    }
}
