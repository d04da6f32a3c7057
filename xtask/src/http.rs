//! The static file server for `dist/` (used by `serve` and by the e2e suite of `test`):
//! a thread per connection, one request each, GET and HEAD, correct MIME types, nothing outside the root.
//! Content-hashed files are cached forever (`public, max-age=31536000, immutable`), everything
//! else is revalidated (`no-cache`); a `.br` or `.gz` copy beside a file is sent with its
//! `Content-Encoding` when the request accepts it (docs/DEPLOY.md).

use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpListener, TcpStream, ToSocketAddrs};
use std::path::{Component, Path, PathBuf};
use std::time::Duration;

use percent_encoding::percent_decode_str;

use crate::Result;
use crate::assets::has_content_hash;

/// How long a connection may take to send its request head, or to take a response.
const IO_TIMEOUT: Duration = Duration::from_secs(30);
/// The longest request head read (request line and headers).
const MAX_HEAD_BYTES: usize = 16 * 1024;

/// A bound server for one folder: a thread per connection, one request per connection
/// (`Connection: close`). Chosen over tiny_http 0.12, whose connection pool could leave a new
/// connection queued behind a browser's idle keep-alive one for minutes: the e2e suite saw a
/// page's module scripts never answered (tests/e2e/lib/harness.mjs names such open requests).
pub struct Site {
    listener: TcpListener,
    root: PathBuf,
}

impl Site {
    /// Listens on `address` for files below `root`.
    ///
    /// # Errors
    /// When the address cannot be bound.
    pub fn bind(address: impl ToSocketAddrs, root: PathBuf) -> Result<Site> {
        let listener = TcpListener::bind(address).map_err(|error| error.to_string())?;
        Ok(Site { listener, root })
    }

    /// The address it listens on (the real port when bound to port 0).
    pub fn address(&self) -> SocketAddr {
        self.listener
            .local_addr()
            .unwrap_or_else(|_| SocketAddr::from(([127, 0, 0, 1], 0)))
    }

    /// Answers requests forever, each connection on a thread of its own.
    pub fn run(self) {
        for stream in self.listener.incoming() {
            let Ok(stream) = stream else { continue };
            let root = self.root.clone();
            std::thread::spawn(move || serve_connection(stream, &root));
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

/// A request as far as the site reads it.
struct RequestHead {
    method: String,
    target: String,
    accept_encoding: String,
}

/// Reads the request line and headers; `None` for a connection that sends nothing readable.
fn read_head(stream: &TcpStream) -> Option<RequestHead> {
    let mut reader = BufReader::new(stream);
    let mut line = String::new();
    let mut read = 0;
    let mut next_line = |line: &mut String| -> Option<()> {
        line.clear();
        let n = reader.read_line(line).ok()?;
        read += n;
        (n > 0 && read <= MAX_HEAD_BYTES).then_some(())
    };
    next_line(&mut line)?;
    let mut parts = line.split_whitespace();
    let method = parts.next()?.to_owned();
    let target = parts.next()?.to_owned();
    let mut accept_encoding = String::new();
    loop {
        next_line(&mut line)?;
        let field = line.trim_end_matches(['\r', '\n']);
        if field.is_empty() {
            break;
        }
        if let Some((name, value)) = field.split_once(':')
            && name.trim().eq_ignore_ascii_case("Accept-Encoding")
        {
            accept_encoding = value.trim().to_owned();
        }
    }
    Some(RequestHead {
        method,
        target,
        accept_encoding,
    })
}

fn serve_connection(mut stream: TcpStream, root: &Path) {
    let _ = stream.set_read_timeout(Some(IO_TIMEOUT));
    let _ = stream.set_write_timeout(Some(IO_TIMEOUT));
    let Some(head) = read_head(&stream) else {
        return;
    };
    let response = answer(&head, root);
    let _ = response.write_to(&mut stream, head.method == "HEAD");
    let _ = stream.flush();
    let _ = stream.shutdown(std::net::Shutdown::Both);
}

/// A response: status, headers, and a body from a file or from memory.
struct Response {
    status: u16,
    headers: Vec<(&'static str, String)>,
    body: Body,
}

enum Body {
    File(File, u64),
    Text(Vec<u8>),
}

impl Response {
    fn with_header(mut self, name: &'static str, value: &str) -> Self {
        self.headers.push((name, value.to_owned()));
        self
    }

    /// Writes the head, and the body unless `head_only` (HEAD: the head says the length).
    fn write_to(self, stream: &mut TcpStream, head_only: bool) -> std::io::Result<()> {
        let length = match &self.body {
            Body::File(_, length) => *length,
            Body::Text(bytes) => bytes.len() as u64,
        };
        let mut head = format!("HTTP/1.1 {} {}\r\n", self.status, reason(self.status));
        for (name, value) in &self.headers {
            head.push_str(&format!("{name}: {value}\r\n"));
        }
        head.push_str(&format!(
            "Content-Length: {length}\r\nConnection: close\r\n\r\n"
        ));
        stream.write_all(head.as_bytes())?;
        if head_only {
            return Ok(());
        }
        match self.body {
            Body::File(mut file, _) => std::io::copy(&mut file, stream).map(|_| ()),
            Body::Text(bytes) => stream.write_all(&bytes),
        }
    }
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        404 => "Not Found",
        405 => "Method Not Allowed",
        _ => "Error",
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

fn answer(request: &RequestHead, root: &Path) -> Response {
    if request.method != "GET" && request.method != "HEAD" {
        return text(405).with_header("Allow", "GET, HEAD");
    }
    let Some(path) = resolve(root, &request.target) else {
        return text(400);
    };
    if !path.is_file() {
        return text(404);
    }
    let (sent, encoding) = match precompressed(&path, &request.accept_encoding) {
        Some((file, encoding)) => (file, Some(encoding)),
        None => (path.clone(), None),
    };
    let Some((file, length)) = File::open(&sent)
        .ok()
        .and_then(|file| Some((file.metadata().ok()?.len(), file)))
        .map(|(length, file)| (file, length))
    else {
        return text(404);
    };
    let mut response = Response {
        status: 200,
        headers: Vec::new(),
        body: Body::File(file, length),
    }
    .with_header("Content-Type", mime_type(&path))
    .with_header("Cache-Control", cache_control(&path))
    .with_header("X-Content-Type-Options", "nosniff")
    .with_header("Vary", "Accept-Encoding");
    if let Some(encoding) = encoding {
        response = response.with_header("Content-Encoding", encoding);
    }
    response
}

/// A plain-text response naming its status, e.g. `404 Not Found`.
fn text(code: u16) -> Response {
    Response {
        status: code,
        headers: Vec::new(),
        body: Body::Text(format!("{code} {}\n", reason(code)).into_bytes()),
    }
    .with_header("Content-Type", "text/plain; charset=utf-8")
    .with_header("Cache-Control", "no-cache")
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
