//! A static file server for `dist/`: enough HTTP/1.1 for a browser (GET and HEAD, the right
//! content types — `application/wasm` lets the browser compile the module while it downloads).

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::thread;
use std::time::Duration;

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("css") => "text/css; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("png") => "image/png",
        Some("svg") => "image/svg+xml",
        _ => "application/octet-stream",
    }
}

/// The file under `root` that `target` names, if it stays inside `root`.
fn resolve(root: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next().unwrap_or("/");
    let mut out = root.to_path_buf();
    for part in path.split('/').filter(|p| !p.is_empty()) {
        if part == ".." || part.contains('\\') {
            return None;
        }
        out.push(part);
    }
    if out.is_dir() {
        out.push("index.html");
    }
    out.is_file().then_some(out)
}

fn answer(root: &Path, stream: TcpStream, latency: Duration) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut line = String::new();
    reader.read_line(&mut line)?;
    loop {
        let mut header = String::new();
        if reader.read_line(&mut header)? == 0 || header == "\r\n" || header == "\n" {
            break;
        }
    }
    let mut parts = line.split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or("/"));
    thread::sleep(latency);
    let mut out = stream;
    if method != "GET" && method != "HEAD" {
        return out
            .write_all(b"HTTP/1.1 405 Method Not Allowed\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
    }
    match resolve(root, target).and_then(|p| std::fs::read(&p).ok().map(|b| (p, b))) {
        Some((path, body)) => {
            let head = format!(
                "HTTP/1.1 200 OK\r\nContent-Type: {}\r\nContent-Length: {}\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n",
                content_type(&path),
                body.len()
            );
            out.write_all(head.as_bytes())?;
            if method == "GET" {
                out.write_all(&body)?;
            }
            Ok(())
        }
        None => out
            .write_all(b"HTTP/1.1 404 Not Found\r\nContent-Length: 9\r\nConnection: close\r\n\r\nnot found"),
    }
}

/// Binds `port` on 127.0.0.1 (0: any free port) and serves `root` from background threads;
/// returns the port.
pub fn start(root: &Path, port: u16) -> Result<u16, String> {
    start_with_latency(root, port, Duration::ZERO)
}

/// [`start`], with every answer held back `latency` after its request is read, as from a
/// host that far away (the round trip; the transfer itself stays local).
pub fn start_with_latency(root: &Path, port: u16, latency: Duration) -> Result<u16, String> {
    let listener = TcpListener::bind(("127.0.0.1", port))
        .map_err(|e| format!("cannot listen on 127.0.0.1:{port}: {e} (try --port with another number)"))?;
    let port = listener.local_addr().map_err(|e| e.to_string())?.port();
    let root = root.to_path_buf();
    thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let root = root.clone();
            thread::spawn(move || {
                // A browser that hangs up mid-answer is not the server's failure.
                let _ = answer(&root, stream, latency);
            });
        }
    });
    Ok(port)
}

/// Serves `root` until interrupted.
pub fn serve_forever(root: &Path, port: u16) -> Result<(), String> {
    let port = start(root, port)?;
    println!("Courtesy is served at http://127.0.0.1:{port}/  (Ctrl-C stops)");
    loop {
        thread::park();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_stay_inside_the_root() {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        assert_eq!(resolve(&root, "/Cargo.toml?x=1"), Some(root.join("Cargo.toml")));
        assert_eq!(resolve(&root, "/../Cargo.toml"), None);
        assert_eq!(resolve(&root, "/nothing-here"), None);
        assert_eq!(content_type(Path::new("a/b.wasm")), "application/wasm");
    }

    /// `loads --latency` stands in for a distant host: the answer is whole, and comes no sooner.
    #[test]
    fn a_server_with_latency_answers_no_sooner_than_it() {
        use std::io::Read;
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let latency = Duration::from_millis(150);
        let port = start_with_latency(&root, 0, latency).unwrap();
        let asked = std::time::Instant::now();
        let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
        stream.write_all(b"GET /Cargo.toml HTTP/1.1\r\nHost: x\r\n\r\n").unwrap();
        let mut answer = String::new();
        stream.read_to_string(&mut answer).unwrap();
        assert!(asked.elapsed() >= latency, "answered after {:?}", asked.elapsed());
        assert!(
            answer.starts_with("HTTP/1.1 200 OK")
                && answer.ends_with(&std::fs::read_to_string(root.join("Cargo.toml")).unwrap())
        );
    }
}
