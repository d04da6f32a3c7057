//! A tiny static file server for `dist/` (used by `serve` and by the e2e suite of `test`):
//! std::net, one thread per connection, GET and HEAD, correct MIME types, no caching.

use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};
use std::time::Duration;

/// Largest request head we read; anything longer is refused.
const MAX_HEAD_BYTES: usize = 16 * 1024;

/// Serves `root` on `listener` forever (each connection on its own thread).
pub fn serve(listener: TcpListener, root: PathBuf) -> std::io::Result<()> {
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        let root = root.clone();
        std::thread::spawn(move || {
            let _ = handle(stream, &root);
        });
    }
    Ok(())
}

/// Binds 127.0.0.1 on a free port and serves `root` from a background thread.
pub fn spawn(root: PathBuf) -> std::io::Result<SocketAddr> {
    let listener = TcpListener::bind(("127.0.0.1", 0))?;
    let address = listener.local_addr()?;
    std::thread::spawn(move || serve(listener, root));
    Ok(address)
}

/// The `Content-Type` for a file name.
pub fn mime_type(path: &Path) -> &'static str {
    let extension = path
        .extension()
        .and_then(|extension| extension.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("html" | "htm") => "text/html; charset=utf-8",
        Some("js" | "mjs") => "text/javascript; charset=utf-8",
        Some("css") => "text/css; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("json" | "map") => "application/json",
        Some("svg") => "image/svg+xml",
        Some("png") => "image/png",
        Some("jpg" | "jpeg") => "image/jpeg",
        Some("ico") => "image/x-icon",
        Some("webp") => "image/webp",
        Some("txt" | "md") => "text/plain; charset=utf-8",
        Some("ts") => "text/plain; charset=utf-8",
        Some("woff2") => "font/woff2",
        _ => "application/octet-stream",
    }
}

/// Maps a request target (`/pkg/webgl/x.js?v=1`) to a file below `root`; `None` when it tries
/// to leave `root` or is malformed.
pub fn resolve(root: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next()?;
    let decoded = percent_decode(path)?;
    if !decoded.starts_with('/') {
        return None;
    }
    let mut file = root.to_path_buf();
    for component in Path::new(&decoded).components() {
        match component {
            Component::RootDir | Component::CurDir => {}
            Component::Normal(part) => file.push(part),
            Component::ParentDir | Component::Prefix(_) => return None,
        }
    }
    if file.is_dir() {
        file.push("index.html");
    }
    Some(file)
}

fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut index = 0;
    while index < bytes.len() {
        if bytes[index] == b'%' {
            let hex = text.get(index + 1..index + 3)?;
            decoded.push(u8::from_str_radix(hex, 16).ok()?);
            index += 3;
        } else {
            decoded.push(bytes[index]);
            index += 1;
        }
    }
    let decoded = String::from_utf8(decoded).ok()?;
    (!decoded.contains('\0')).then_some(decoded)
}

fn handle(stream: TcpStream, root: &Path) -> std::io::Result<()> {
    stream.set_read_timeout(Some(Duration::from_secs(30)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request_line = String::new();
    reader.read_line(&mut request_line)?;
    let mut head_bytes = request_line.len();
    loop {
        let mut header = String::new();
        let read = reader.read_line(&mut header)?;
        head_bytes += read;
        if read == 0 || header == "\r\n" || header == "\n" {
            break;
        }
        if head_bytes > MAX_HEAD_BYTES {
            return respond_text(stream, "431 Request Header Fields Too Large", false);
        }
    }
    let mut parts = request_line.split_whitespace();
    let (Some(method), Some(target)) = (parts.next(), parts.next()) else {
        return respond_text(stream, "400 Bad Request", false);
    };
    let with_body = match method {
        "GET" => true,
        "HEAD" => false,
        _ => return respond_text(stream, "405 Method Not Allowed", true),
    };
    let Some(file) = resolve(root, target) else {
        return respond_text(stream, "400 Bad Request", with_body);
    };
    match std::fs::read(&file) {
        Ok(body) => respond(stream, "200 OK", mime_type(&file), &body, with_body),
        Err(_) => respond_text(stream, "404 Not Found", with_body),
    }
}

fn respond_text(stream: TcpStream, status: &str, with_body: bool) -> std::io::Result<()> {
    let body = format!("{status}\n");
    respond(
        stream,
        status,
        "text/plain; charset=utf-8",
        body.as_bytes(),
        with_body,
    )
}

fn respond(
    mut stream: TcpStream,
    status: &str,
    content_type: &str,
    body: &[u8],
    with_body: bool,
) -> std::io::Result<()> {
    let allow = if status.starts_with("405") {
        "Allow: GET, HEAD\r\n"
    } else {
        ""
    };
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {content_type}\r\nContent-Length: {}\r\n\
         Cache-Control: no-cache\r\nX-Content-Type-Options: nosniff\r\n{allow}Connection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    if with_body {
        stream.write_all(body)?;
    }
    stream.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    fn request(address: SocketAddr, head: &str) -> String {
        let mut stream = TcpStream::connect(address).expect("connect");
        stream.write_all(head.as_bytes()).expect("send");
        let mut response = String::new();
        stream.read_to_string(&mut response).expect("read");
        response
    }

    fn temp_site() -> PathBuf {
        let root = std::env::temp_dir().join(format!("xtask-http-test-{}", std::process::id()));
        std::fs::create_dir_all(root.join("pkg")).expect("mkdir");
        std::fs::write(root.join("index.html"), "<!doctype html><p>hi</p>").expect("write");
        std::fs::write(root.join("pkg/a.wasm"), b"\0asm\x01\0\0\0").expect("write");
        root
    }

    #[test]
    fn mime_types_follow_the_extension() {
        assert_eq!(
            mime_type(Path::new("x/rm501_teachbox_bg.wasm")),
            "application/wasm"
        );
        assert!(mime_type(Path::new("a.js")).starts_with("text/javascript"));
        assert!(mime_type(Path::new("a.mjs")).starts_with("text/javascript"));
        assert!(mime_type(Path::new("a.css")).starts_with("text/css"));
        assert_eq!(mime_type(Path::new("a.svg")), "image/svg+xml");
        assert_eq!(mime_type(Path::new("sizes.json")), "application/json");
        assert_eq!(mime_type(Path::new("noext")), "application/octet-stream");
    }

    #[test]
    fn resolve_stays_inside_the_root() {
        let root = Path::new("/srv/site");
        assert_eq!(resolve(root, "/pkg/a.js?v=2"), Some(root.join("pkg/a.js")));
        assert_eq!(resolve(root, "/a%20b.css"), Some(root.join("a b.css")));
        assert_eq!(resolve(root, "/../etc/passwd"), None);
        assert_eq!(resolve(root, "/pkg/%2e%2e/%2e%2e/etc/passwd"), None);
        assert_eq!(resolve(root, "no-slash"), None);
        assert_eq!(resolve(root, "/bad%zz"), None);
    }

    #[test]
    fn serves_get_head_and_404() {
        let root = temp_site();
        let address = spawn(root.clone()).expect("spawn server");

        let index = request(address, "GET / HTTP/1.1\r\nHost: x\r\n\r\n");
        assert!(index.starts_with("HTTP/1.1 200 OK\r\n"), "{index}");
        assert!(index.contains("Content-Type: text/html"), "{index}");
        assert!(index.ends_with("<p>hi</p>"), "{index}");

        let wasm_head = request(address, "HEAD /pkg/a.wasm HTTP/1.1\r\n\r\n");
        assert!(
            wasm_head.contains("Content-Type: application/wasm\r\n"),
            "{wasm_head}"
        );
        assert!(wasm_head.contains("Content-Length: 8\r\n"), "{wasm_head}");
        assert!(
            wasm_head.ends_with("\r\n\r\n"),
            "HEAD has no body: {wasm_head}"
        );

        let missing = request(address, "GET /nope.js HTTP/1.1\r\n\r\n");
        assert!(
            missing.starts_with("HTTP/1.1 404 Not Found\r\n"),
            "{missing}"
        );

        let post = request(address, "POST / HTTP/1.1\r\nContent-Length: 0\r\n\r\n");
        assert!(post.starts_with("HTTP/1.1 405"), "{post}");

        let _ = std::fs::remove_dir_all(root);
    }
}
