//! The static file server for `dist/` (used by `serve` and by the e2e suite of `test`):
//! tiny_http, a few worker threads, GET and HEAD, correct MIME types, nothing outside the root.
//! Content-hashed files are cached forever (`public, max-age=31536000, immutable`), everything
//! else is revalidated (`no-cache`); a `.br` or `.gz` copy beside a file is sent with its
//! `Content-Encoding` when the request accepts it (docs/DEPLOY.md).

use std::fs::File;
use std::net::{SocketAddr, ToSocketAddrs};
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use percent_encoding::percent_decode_str;
use tiny_http::{Header, Method, Request, Response, Server, StatusCode};

use crate::Result;
use crate::assets::has_content_hash;

/// Threads answering requests (the page loads a handful of files at once).
const WORKERS: usize = 4;

/// A bound server for one folder.
pub struct Site {
    server: Arc<Server>,
    root: PathBuf,
}

impl Site {
    /// Listens on `address` for files below `root`.
    ///
    /// # Errors
    /// When the address cannot be bound.
    pub fn bind(address: impl ToSocketAddrs, root: PathBuf) -> Result<Site> {
        let server = Server::http(address).map_err(|error| error.to_string())?;
        Ok(Site {
            server: Arc::new(server),
            root,
        })
    }

    /// The address it listens on (the real port when bound to port 0).
    pub fn address(&self) -> SocketAddr {
        self.server
            .server_addr()
            .to_ip()
            .unwrap_or_else(|| SocketAddr::from(([127, 0, 0, 1], 0)))
    }

    /// Answers requests forever.
    pub fn run(self) {
        let workers: Vec<_> = (1..WORKERS)
            .map(|_| {
                let server = Arc::clone(&self.server);
                let root = self.root.clone();
                std::thread::spawn(move || answer_all(&server, &root))
            })
            .collect();
        answer_all(&self.server, &self.root);
        for worker in workers {
            let _ = worker.join();
        }
    }
}

/// Binds 127.0.0.1 on a free port and serves `root` from background threads.
///
/// # Errors
/// When no port can be bound.
pub fn spawn(root: PathBuf) -> Result<SocketAddr> {
    let site = Site::bind(("127.0.0.1", 0), root)?;
    let address = site.address();
    std::thread::spawn(move || site.run());
    Ok(address)
}

fn answer_all(server: &Server, root: &Path) {
    for request in server.incoming_requests() {
        answer(request, root);
    }
}

/// The `Content-Type` for a file name: the file types of the site, text as UTF-8.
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
        Some("txt" | "md" | "ts") => "text/plain; charset=utf-8",
        Some("woff2") => "font/woff2",
        Some("gz") => "application/gzip",
        _ => "application/octet-stream",
    }
}

/// Maps a request target (`/pkg/webgl/x.js?v=1`) to a file below `root`; `None` when it tries
/// to leave `root` or is malformed.
pub fn resolve(root: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next()?;
    let decoded = percent_decode_str(path).decode_utf8().ok()?;
    if !decoded.starts_with('/') || decoded.contains('\0') {
        return None;
    }
    let mut file = root.to_path_buf();
    for component in Path::new(decoded.as_ref()).components() {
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

/// `Cache-Control` for a file: forever for a content-hashed name (a new content is a new
/// name), else revalidate on every use (`index.html`, `sw.js`, `rm501-teachbox.js`, …).
pub fn cache_control(path: &Path) -> &'static str {
    if has_content_hash(&path.to_string_lossy()) {
        "public, max-age=31536000, immutable"
    } else {
        "no-cache"
    }
}

/// The precompressed copy of `path` to send for an `Accept-Encoding` header value, and its
/// `Content-Encoding`: `.br` before `.gz`, only when the request accepts it and the file exists.
pub fn precompressed(path: &Path, accept_encoding: &str) -> Option<(PathBuf, &'static str)> {
    let accepts = |coding: &str| {
        accept_encoding.split(',').any(|part| {
            let mut fields = part.split(';');
            let name = fields.next().unwrap_or("").trim();
            let refused = fields.any(|field| {
                field
                    .trim()
                    .strip_prefix("q=")
                    .is_some_and(|q| q.trim().parse::<f32>() == Ok(0.0))
            });
            name.eq_ignore_ascii_case(coding) && !refused
        })
    };
    [("br", "br"), ("gz", "gzip")]
        .into_iter()
        .find_map(|(suffix, coding)| {
            let mut file = path.as_os_str().to_owned();
            file.push(format!(".{suffix}"));
            let file = PathBuf::from(file);
            (accepts(coding) && file.is_file()).then_some((file, coding))
        })
}

fn header(name: &str, value: &str) -> Header {
    Header::from_bytes(name, value).expect("an ASCII header")
}

fn answer(request: Request, root: &Path) {
    if !matches!(request.method(), Method::Get | Method::Head) {
        let response = text(405).with_header(header("Allow", "GET, HEAD"));
        let _ = request.respond(response);
        return;
    }
    let Some(path) = resolve(root, request.url()) else {
        let _ = request.respond(text(400));
        return;
    };
    if !path.is_file() {
        let _ = request.respond(text(404));
        return;
    }
    let accept_encoding = request
        .headers()
        .iter()
        .find(|field| field.field.equiv("Accept-Encoding"))
        .map(|field| field.value.as_str().to_owned())
        .unwrap_or_default();
    let (sent, encoding) = match precompressed(&path, &accept_encoding) {
        Some((file, encoding)) => (file, Some(encoding)),
        None => (path.clone(), None),
    };
    let Some(file) = File::open(&sent).ok() else {
        let _ = request.respond(text(404));
        return;
    };
    // HEAD: tiny_http sends the head only. A Content-Length always (no chunked encoding).
    let mut response = Response::from_file(file)
        .with_header(header("Content-Type", mime_type(&path)))
        .with_header(header("Cache-Control", cache_control(&path)))
        .with_header(header("X-Content-Type-Options", "nosniff"))
        .with_header(header("Vary", "Accept-Encoding"))
        .with_chunked_threshold(usize::MAX);
    if let Some(encoding) = encoding {
        response = response.with_header(header("Content-Encoding", encoding));
    }
    let _ = request.respond(response);
}

/// A plain-text response naming its status, e.g. `404 Not Found`.
fn text(code: u16) -> Response<std::io::Cursor<Vec<u8>>> {
    let status = StatusCode(code);
    Response::from_string(format!("{code} {}\n", status.default_reason_phrase()))
        .with_status_code(status)
        .with_header(header("Content-Type", "text/plain; charset=utf-8"))
        .with_header(header("Cache-Control", "no-cache"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{Read, Write};
    use std::net::TcpStream;

    fn request(address: SocketAddr, head: &str) -> String {
        let mut stream = TcpStream::connect(address).expect("connect");
        stream.write_all(head.as_bytes()).expect("send");
        let mut response = String::new();
        stream.read_to_string(&mut response).expect("read");
        response
    }

    fn temp_site(test: &str) -> PathBuf {
        let root = std::env::temp_dir().join(format!("xtask-http-{test}-{}", std::process::id()));
        std::fs::create_dir_all(root.join("pkg")).expect("mkdir");
        std::fs::write(root.join("index.html"), "<!doctype html><p>hi</p>").expect("write");
        std::fs::write(root.join("pkg/a.wasm"), b"\0asm\x01\0\0\0").expect("write");
        std::fs::write(root.join("app-0123456789.js"), "export {};").expect("write");
        std::fs::write(root.join("app-0123456789.js.gz"), "GZ").expect("write");
        std::fs::write(root.join("app-0123456789.js.br"), "BR").expect("write");
        root
    }

    #[test]
    fn hashed_names_are_immutable_the_rest_revalidates() {
        let immutable = "public, max-age=31536000, immutable";
        assert_eq!(
            cache_control(Path::new("/d/pkg/webgl/rm501_teachbox_bg-3f9a1c2e0a.wasm")),
            immutable
        );
        assert_eq!(cache_control(Path::new("/d/app-1a2b3c4d5e.js")), immutable);
        assert_eq!(
            cache_control(Path::new("/d/style-1a2b3c4d5e.css")),
            immutable
        );
        for kept in [
            "/d/index.html",
            "/d/sw.js",
            "/d/rm501-teachbox.js",
            "/d/examples/two-arms.html",
            "/d/favicon.svg",
        ] {
            assert_eq!(cache_control(Path::new(kept)), "no-cache", "{kept}");
        }
    }

    #[test]
    fn precompressed_copies_follow_accept_encoding() {
        let root = temp_site("encoding");
        let js = root.join("app-0123456789.js");
        let pick = |accept: &str| {
            precompressed(&js, accept).map(|(file, coding)| {
                (
                    file.extension().map(|e| e.to_string_lossy().into_owned()),
                    coding,
                )
            })
        };
        assert_eq!(
            pick("gzip, deflate, br, zstd"),
            Some((Some("br".to_owned()), "br"))
        );
        assert_eq!(pick("gzip"), Some((Some("gz".to_owned()), "gzip")));
        assert_eq!(
            pick("br;q=0, gzip;q=0.5"),
            Some((Some("gz".to_owned()), "gzip"))
        );
        assert_eq!(pick(""), None);
        assert_eq!(pick("identity"), None);
        assert_eq!(
            precompressed(&root.join("index.html"), "br, gzip"),
            None,
            "no copy, no encoding"
        );

        let address = spawn(root.clone()).expect("spawn server");
        let br = request(
            address,
            "GET /app-0123456789.js HTTP/1.1\r\nAccept-Encoding: gzip, br\r\nConnection: close\r\n\r\n",
        );
        assert!(br.contains("Content-Encoding: br\r\n"), "{br}");
        assert!(
            br.contains("Content-Type: text/javascript; charset=utf-8\r\n"),
            "{br}"
        );
        assert!(
            br.contains("Cache-Control: public, max-age=31536000, immutable\r\n"),
            "{br}"
        );
        assert!(br.ends_with("\r\n\r\nBR"), "{br}");
        let plain = request(
            address,
            "GET /app-0123456789.js HTTP/1.1\r\nConnection: close\r\n\r\n",
        );
        assert!(!plain.contains("Content-Encoding"), "{plain}");
        assert!(plain.ends_with("export {};"), "{plain}");
        let index = request(
            address,
            "GET / HTTP/1.1\r\nAccept-Encoding: br\r\nConnection: close\r\n\r\n",
        );
        assert!(
            index.contains("Cache-Control: no-cache\r\n") && !index.contains("Content-Encoding"),
            "{index}"
        );
        let _ = std::fs::remove_dir_all(root);
    }

    #[test]
    fn mime_types_follow_the_extension() {
        assert_eq!(
            mime_type(Path::new("x/rm501_teachbox_bg.wasm")),
            "application/wasm"
        );
        assert!(mime_type(Path::new("a.js")).starts_with("text/javascript"));
        assert!(mime_type(Path::new("a.mjs")).starts_with("text/javascript"));
        assert!(mime_type(Path::new("a.CSS")).starts_with("text/css"));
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
        assert_eq!(resolve(root, "/pkg/..%2f..%2fetc/passwd"), None);
        assert_eq!(resolve(root, "no-slash"), None);
        assert_eq!(resolve(root, "/nul%00.js"), None);
        assert_eq!(resolve(root, "/bad%ff"), None);
    }

    #[test]
    fn serves_get_head_and_404() {
        let root = temp_site("serve");
        let address = spawn(root.clone()).expect("spawn server");

        let index = request(address, "GET / HTTP/1.1\r\nConnection: close\r\n\r\n");
        assert!(index.starts_with("HTTP/1.1 200 OK\r\n"), "{index}");
        assert!(
            index.contains("Content-Type: text/html; charset=utf-8\r\n"),
            "{index}"
        );
        assert!(index.ends_with("<p>hi</p>"), "{index}");

        let wasm_head = request(
            address,
            "HEAD /pkg/a.wasm HTTP/1.1\r\nConnection: close\r\n\r\n",
        );
        assert!(wasm_head.starts_with("HTTP/1.1 200 OK\r\n"), "{wasm_head}");
        assert!(
            wasm_head.contains("Content-Type: application/wasm\r\n"),
            "{wasm_head}"
        );
        assert!(wasm_head.contains("Content-Length: 8\r\n"), "{wasm_head}");
        assert!(
            wasm_head.ends_with("\r\n\r\n"),
            "HEAD has no body: {wasm_head}"
        );

        for target in ["/nope.js", "/pkg"] {
            let missing = request(
                address,
                &format!("GET {target} HTTP/1.1\r\nConnection: close\r\n\r\n"),
            );
            assert!(
                missing.starts_with("HTTP/1.1 404 Not Found\r\n"),
                "{target}: {missing}"
            );
        }

        let escape = request(
            address,
            "GET /pkg/%2e%2e/%2e%2e/etc/passwd HTTP/1.1\r\nConnection: close\r\n\r\n",
        );
        assert!(escape.starts_with("HTTP/1.1 400"), "{escape}");

        let post = request(
            address,
            "POST / HTTP/1.1\r\nContent-Length: 0\r\nConnection: close\r\n\r\n",
        );
        assert!(post.starts_with("HTTP/1.1 405"), "{post}");
        assert!(post.contains("Allow: GET, HEAD\r\n"), "{post}");

        let _ = std::fs::remove_dir_all(root);
    }
}
