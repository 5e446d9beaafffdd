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

/// A LEB128 number at `at`: its value and where it ends.
fn leb128(b: &[u8], mut at: usize) -> Result<(usize, usize), String> {
    let (mut value, mut shift) = (0usize, 0);
    loop {
        let byte = *b.get(at).ok_or("the wasm module is truncated")?;
        at += 1;
        value |= usize::from(byte & 0x7f) << shift;
        if byte & 0x80 == 0 {
            return Ok((value, at));
        }
        shift += 7;
        if shift > 35 {
            return Err("the wasm module has a malformed section size".into());
        }
    }
}

/// The module without its `name` custom section: function names for debuggers and profilers,
/// 2.4 MB of the 13.7 MB module (0.6 MB gzipped), which the page never reads.
fn without_names(wasm: &[u8]) -> Result<Vec<u8>, String> {
    if wasm.len() < 8 || &wasm[..4] != b"\0asm" {
        return Err("wasm-bindgen's output is not a wasm module".into());
    }
    let mut out = wasm[..8].to_vec();
    let mut at = 8;
    while at < wasm.len() {
        let (size, body) = leb128(wasm, at + 1)?;
        let end =
            body.checked_add(size).filter(|&e| e <= wasm.len()).ok_or("the wasm module is truncated")?;
        let is_names = wasm[at] == 0 && {
            let (len, name) = leb128(wasm, body)?;
            wasm.get(name..name + len) == Some(b"name".as_slice())
        };
        if !is_names {
            out.extend_from_slice(&wasm[at..end]);
        }
        at = end;
    }
    Ok(out)
}

/// Gzipped size of `path` in bytes (by the system's gzip, as a static host would send it).
pub fn gzip_size(path: &Path) -> Result<u64, String> {
    let out = Command::new("gzip").arg("-9c").arg(path).output().map_err(|e| format!("gzip: {e}"))?;
    Ok(out.stdout.len() as u64)
}

/// Builds the page into `dist`: the wasm module (`web` profile), its no-modules JS glue, the
/// HTML, CSS and worker script. With `COURTESY_WASM_OPT=1` and binaryen 132 installed, the
/// module is also shrunk by `wasm-opt -Oz` (about two minutes).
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
    if dist.exists() {
        fs::remove_dir_all(dist).map_err(|e| format!("could not clear {}: {e}", dist.display()))?;
    }
    let pkg = dist.join("pkg");
    fs::create_dir_all(&pkg).map_err(|e| format!("could not create {}: {e}", pkg.display()))?;
    status(
        Command::new("wasm-bindgen")
            .arg(&wasm)
            .args(["--target", "no-modules", "--no-typescript", "--out-dir"])
            .arg(&pkg),
    )
    .map_err(|e| {
        format!(
            "{e}\n(wasm-bindgen-cli must match Cargo.lock's wasm-bindgen: bash .ci/install.sh installs it)"
        )
    })?;
    let bg = pkg.join("courtesy_web_bg.wasm");
    // Not `strip = true` in the profile: wasm-bindgen reads the module's target_features
    // section, which stripping removes too.
    let module = fs::read(&bg).map_err(|e| format!("{}: {e}", bg.display()))?;
    fs::write(&bg, without_names(&module)?).map_err(|e| format!("{}: {e}", bg.display()))?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_name_section_goes() {
        // Header, a type section (id 1, 1 byte), a custom "name" section, a custom "other" one.
        let mut m = b"\0asm\x01\0\0\0".to_vec();
        m.extend([1, 1, 0]);
        m.extend([0, 7, 4, b'n', b'a', b'm', b'e', 9, 9]);
        m.extend([0, 6, 5, b'o', b't', b'h', b'e', b'r']);
        let mut want = m[..11].to_vec();
        want.extend([0, 6, 5, b'o', b't', b'h', b'e', b'r']);
        assert_eq!(without_names(&m).unwrap(), want);
        assert!(without_names(&m[..14]).unwrap_err().contains("truncated"));
        assert!(without_names(b"not wasm").is_err());
    }
}
