//! `cargo xtask dist`: the static site.

use std::fs;
use std::path::Path;
use std::process::Command;

/// The Chromium-tested wasm-opt (npm binaryen 132); Debian's is broken for Yew's wasm.
const WASM_OPT: &str = "/opt/binaryen/node_modules/.bin/wasm-opt";

fn status(cmd: &mut Command) -> Result<(), String> {
    let shown = format!("{cmd:?}");
    eprintln!("dist: {shown}");
    let st = cmd.status().map_err(|e| format!("could not run {shown}: {e}"))?;
    if st.success() {
        Ok(())
    } else {
        Err(format!("{shown} failed ({st})"))
    }
}

/// Gzipped size of `path` in bytes (by the system's gzip, as a static host would send it).
pub fn gzip_size(path: &Path) -> Result<u64, String> {
    let out = Command::new("gzip").arg("-9c").arg(path).output().map_err(|e| format!("gzip: {e}"))?;
    Ok(out.stdout.len() as u64)
}

/// The suffix wasm-ld gives the wrapper it puts around an export to run every static constructor
/// first, which it does only when no code of the module calls `__wasm_call_ctors` itself.
const WRAPPED_EXPORT: &[u8] = b".command_export";

/// Refuses a module (as cargo built it, with its function names) whose exports run the static
/// constructors on every call: `web/src/constructors.rs` runs them once, and without it each call
/// from JavaScript re-ran tract's hundred (measured in `docs/web.md`). A module without the
/// names to tell is refused too, rather than passed unchecked.
fn refuse_wrapped_exports(wasm: &[u8], path: &Path) -> Result<(), String> {
    let has = |name: &[u8]| wasm.windows(name.len()).any(|w| w == name);
    if !has(b"__wasm_call_ctors") {
        return Err(format!(
            "{} has no function names (`__wasm_call_ctors` is not among them), so its exports cannot be \
             checked for constructor wrappers: keep the name section in the `web` profile",
            path.display()
        ));
    }
    if has(WRAPPED_EXPORT) {
        return Err(format!(
            "{}: the exports are wrapped to run the static constructors on every call (wasm-ld's \
             `.command_export`): some code of the module must call `__wasm_call_ctors` itself \
             (web/src/constructors.rs)",
            path.display()
        ));
    }
    Ok(())
}

/// Builds the page into `dist`: the wasm module (`web` profile), its no-modules JS glue, the
/// HTML, CSS and worker script. With `COURTESY_WASM_OPT=1` and binaryen 132 installed, the
/// module is also shrunk by `wasm-opt -Oz` (about five minutes).
pub fn build(root: &Path, dist: &Path) -> Result<(), String> {
    status(Command::new(env!("CARGO")).current_dir(root).args([
        "build",
        "--package",
        "courtesy-web",
        "--lib",
        "--target",
        "wasm32-unknown-unknown",
        "--profile",
        "web",
    ]))?;
    let wasm = root.join("target/wasm32-unknown-unknown/web/courtesy_web.wasm");
    let built = fs::read(&wasm).map_err(|e| format!("could not read {}: {e}", wasm.display()))?;
    refuse_wrapped_exports(&built, &wasm)?;
    if dist.exists() {
        fs::remove_dir_all(dist).map_err(|e| format!("could not clear {}: {e}", dist.display()))?;
    }
    let pkg = dist.join("pkg");
    fs::create_dir_all(&pkg).map_err(|e| format!("could not create {}: {e}", pkg.display()))?;
    status(
        Command::new("wasm-bindgen")
            .arg(&wasm)
            // The `name` section (function names for debuggers and profilers, 0.6 MB gzipped)
            // is never read by the page. Not `strip = true` in the profile: wasm-bindgen reads
            // the module's target_features section, which stripping removes too.
            .args(["--target", "no-modules", "--no-typescript", "--remove-name-section", "--out-dir"])
            .arg(&pkg),
    )
    .map_err(|e| {
        format!(
            "{e}\n(wasm-bindgen-cli must match Cargo.lock's wasm-bindgen: bash .ci/install.sh installs it)"
        )
    })?;
    let bg = pkg.join("courtesy_web_bg.wasm");
    if std::env::var("COURTESY_WASM_OPT").is_ok_and(|v| v == "1") && Path::new(WASM_OPT).exists() {
        status(
            Command::new(WASM_OPT)
                .arg("-Oz")
                .arg("--enable-bulk-memory")
                .arg("--enable-nontrapping-float-to-int")
                .arg(&bg)
                .arg("-o")
                .arg(&bg),
        )?;
    }
    let mut files = vec![
        (root.join("index.html"), dist.join("index.html")),
        (root.join("web/static/style.css"), dist.join("style.css")),
        (root.join("web/static/worker.js"), dist.join("worker.js")),
    ];
    // The learned models, which the worker fetches for the world in use.
    let mut models: [u64; 2] = [0, 0];
    for (i, world) in ["restaurant", "home"].into_iter().enumerate() {
        let from = root.join("models").join(world);
        fs::create_dir_all(dist.join("models").join(world))
            .map_err(|e| format!("{}: {e}", dist.display()))?;
        let entries = fs::read_dir(&from).map_err(|e| format!("could not read {}: {e}", from.display()))?;
        for entry in entries.flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|x| x == "onnx") {
                models[i] += gzip_size(&path)?;
                files.push((path.clone(), dist.join("models").join(world).join(entry.file_name())));
            }
        }
    }
    for (from, to) in files {
        fs::copy(&from, &to)
            .map_err(|e| format!("could not copy {} to {}: {e}", from.display(), to.display()))?;
    }
    let js = pkg.join("courtesy_web.js");
    let (w, j) = (gzip_size(&bg)?, gzip_size(&js)?);
    let raw = fs::metadata(&bg).map(|m| m.len()).unwrap_or(0);
    eprintln!(
        "dist: wrote {} — wasm {:.2} MB ({:.2} MB gzipped), JS {:.1} KB gzipped; wasm + JS gzipped {:.2} MB; \
         learned models gzipped: restaurant {:.2} MB, home {:.2} MB (fetched for the world in use)",
        dist.display(),
        raw as f64 / 1e6,
        w as f64 / 1e6,
        j as f64 / 1e3,
        (w + j) as f64 / 1e6,
        models[0] as f64 / 1e6,
        models[1] as f64 / 1e6,
    );
    Ok(())
}
