//! The deployable part of `cargo xtask dist`: content-hashed asset names, the service worker's
//! precache list, and `.gz` / `.br` files beside each asset (issue 11 §3).
//!
//! The site is handled in memory as a map from its `/`-separated path below `dist/` to the file's
//! bytes, so every step here is a pure function with unit tests; `dist.rs` reads and writes the
//! folder.
//!
//! **Hashing.** Every `.js`, `.mjs`, `.wasm` and `.css` file gets `-<10 hex digits of SHA-256>`
//! before its extension, except the names a page or a lecturer links to, which keep theirs
//! ([`keeps_name`]: `index.html`, `rm501-teachbox.js`, `sw.js`, everything under `examples/`).
//! A file's hash is taken over its content *after* its references were rewritten, so the files
//! are processed leaves first: the wasm, then wasm-bindgen's glue that names it, then the page
//! modules that import the glue. References are found by [`references`]: in scripts static
//! `import … from '…'`, `export … from '…'`, `import '…'`, `import('…')` and
//! `new URL('…', import.meta.url)`; in style sheets `url(…)` and `@import '…'`; in HTML
//! `<script src>` and `<link href>`. Only relative references to a file type of the site count
//! (`./x.js`, `x.wasm`, `../style.css`; not `#top`, `/abs`, `https://…`, `data:`, nor
//! `./types/handle` without an extension, as in the JSDoc types). A reference to a file that is
//! not there is an error naming both files.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::io::{Read, Write};

use sha2::{Digest, Sha256};

/// A site: each file's path below the site's root (`pkg/webgl/x.js`) and its bytes.
pub type Files = BTreeMap<String, Vec<u8>>;

/// Hex digits of the content hash in a file name.
pub const HASH_DIGITS: usize = 10;

/// File types that get a content-hashed name (unless [`keeps_name`]).
const HASHED_EXTENSIONS: [&str; 4] = ["js", "mjs", "wasm", "css"];

/// File types that are searched for references.
const SCANNED_EXTENSIONS: [&str; 5] = ["js", "mjs", "css", "html", "htm"];

/// File types a reference may name (anything else, e.g. `./types/handle`, is no reference).
const REFERENCED_EXTENSIONS: [&str; 13] = [
    "js", "mjs", "wasm", "css", "html", "htm", "svg", "json", "png", "jpg", "jpeg", "webp", "woff2",
];

/// File types that get precompressed `.gz` and `.br` files beside them.
pub const COMPRESSED_EXTENSIONS: [&str; 7] = ["js", "mjs", "wasm", "css", "html", "svg", "json"];

/// The service worker script (keeps its name; filled in by [`fill_service_worker`]).
pub const SERVICE_WORKER: &str = "sw.js";

/// What can go wrong while hashing or filling in the worker.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum AssetError {
    /// `from` refers to `reference`, which resolves to `target`, a file the site does not have.
    MissingReference {
        from: String,
        reference: String,
        target: String,
    },
    /// `from` refers to `reference`, which leaves the site's root.
    OutsideRoot { from: String, reference: String },
    /// These files refer to each other in a circle, so none can be hashed first.
    Cycle { files: Vec<String> },
    /// The service worker lacks the line that carries `marker`.
    MissingMarker { file: String, marker: String },
}

impl fmt::Display for AssetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AssetError::MissingReference {
                from,
                reference,
                target,
            } => write!(
                f,
                "{from} refers to `{reference}`, but there is no file {target}"
            ),
            AssetError::OutsideRoot { from, reference } => {
                write!(f, "{from} refers to `{reference}`, outside the site")
            }
            AssetError::Cycle { files } => write!(
                f,
                "these files refer to each other in a circle, none can be content-hashed first: {}",
                files.join(", ")
            ),
            AssetError::MissingMarker { file, marker } => {
                write!(f, "{file} has no line with the marker {marker}")
            }
        }
    }
}

impl std::error::Error for AssetError {}

/// One reference inside a file: the byte range of its path part (without `?query` or
/// `#fragment`) and the site path it resolves to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reference {
    /// Byte range of the path part in the referring file.
    pub span: std::ops::Range<usize>,
    /// The path part as written, e.g. `./pkg/webgl/rm501_teachbox.js`.
    pub written: String,
    /// What it resolves to, below the site's root, e.g. `pkg/webgl/rm501_teachbox.js`.
    pub target: String,
}

/// The outcome of [`hash_site`].
#[derive(Debug, Clone)]
pub struct Hashed {
    /// The site with hashed names and rewritten references.
    pub files: Files,
    /// Each hashed file's old path → its new path.
    pub renamed: BTreeMap<String, String>,
    /// The old paths of the hashed files, in the order they were processed (leaves first).
    pub order: Vec<String>,
}

fn extension(path: &str) -> Option<String> {
    let name = path.rsplit('/').next().unwrap_or(path);
    name.rsplit_once('.')
        .map(|(_, extension)| extension.to_ascii_lowercase())
}

/// Whether the file at `path` keeps its name: the page and the element that others link to, the
/// worker (its URL is its identity), and the demo pages.
pub fn keeps_name(path: &str) -> bool {
    matches!(path, "index.html" | "rm501-teachbox.js" | SERVICE_WORKER)
        || path.starts_with("examples/")
}

/// Whether the file at `path` is renamed with its content hash.
pub fn gets_hashed_name(path: &str) -> bool {
    !keeps_name(path)
        && extension(path).is_some_and(|extension| HASHED_EXTENSIONS.contains(&extension.as_str()))
}

/// Whether a file name carries a content hash as [`hashed_name`] writes it for a hashed file
/// type (`name-<≥ 8 lower-case hex digits>.js|mjs|wasm|css`).
pub fn has_content_hash(path: &str) -> bool {
    let name = path.rsplit('/').next().unwrap_or(path);
    let Some((stem, extension)) = name.rsplit_once('.') else {
        return false;
    };
    if !HASHED_EXTENSIONS.contains(&extension) {
        return false;
    }
    let Some((_, hash)) = stem.rsplit_once('-') else {
        return false;
    };
    hash.len() >= 8
        && hash
            .bytes()
            .all(|byte| matches!(byte, b'0'..=b'9' | b'a'..=b'f'))
}

/// Lower-case hex of SHA-256 over `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|byte| format!("{byte:02x}"))
        .collect()
}

/// `dir/name.ext` → `dir/name-<hash>.ext`, the hash taken over `content`.
pub fn hashed_name(path: &str, content: &[u8]) -> String {
    let hash = &sha256_hex(content)[..HASH_DIGITS];
    let (dir, name) = match path.rsplit_once('/') {
        Some((dir, name)) => (format!("{dir}/"), name),
        None => (String::new(), path),
    };
    match name.rsplit_once('.') {
        Some((stem, extension)) => format!("{dir}{stem}-{hash}.{extension}"),
        None => format!("{dir}{name}-{hash}"),
    }
}

/// Whether `written` is a relative reference to a file type of the site.
fn is_file_reference(written: &str) -> bool {
    !written.is_empty()
        && !written.starts_with('/')
        && !written.contains(':')
        && extension(written)
            .is_some_and(|extension| REFERENCED_EXTENSIONS.contains(&extension.as_str()))
}

/// `written`, relative to the file at `from`, as a path below the root; `None` above the root.
fn resolve(from: &str, written: &str) -> Option<String> {
    let mut parts: Vec<&str> = from.split('/').collect();
    parts.pop();
    for part in written.split('/') {
        match part {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            part => parts.push(part),
        }
    }
    Some(parts.join("/"))
}

fn is_identifier_byte(byte: u8) -> bool {
    byte.is_ascii_alphanumeric() || byte == b'_' || byte == b'$'
}

fn skip_space(text: &[u8], mut at: usize) -> usize {
    while at < text.len() && text[at].is_ascii_whitespace() {
        at += 1;
    }
    at
}

/// The quoted string literal starting at `at` (a quote): the byte range of its content.
fn quoted(text: &[u8], at: usize) -> Option<std::ops::Range<usize>> {
    let quote = *text.get(at)?;
    if !matches!(quote, b'\'' | b'"' | b'`') {
        return None;
    }
    let start = at + 1;
    let length = text[start..]
        .iter()
        .position(|&byte| byte == quote || byte == b'\n' || byte == b'\\')?;
    (text[start + length] == quote).then_some(start..start + length)
}

/// Every start of `word` in `text` that is a whole word.
fn words<'a>(text: &'a [u8], word: &'a str) -> impl Iterator<Item = usize> + 'a {
    let word = word.as_bytes();
    (0..text.len().saturating_sub(word.len() - 1)).filter(move |&at| {
        text[at..].starts_with(word)
            && (at == 0 || !is_identifier_byte(text[at - 1]))
            && text
                .get(at + word.len())
                .is_none_or(|&byte| !is_identifier_byte(byte))
    })
}

/// Literal ranges in a script: `from '…'`, `import '…'`, `import('…')`,
/// `new URL('…', import.meta.url)`.
fn script_literals(text: &[u8]) -> Vec<std::ops::Range<usize>> {
    let mut found = Vec::new();
    for at in words(text, "from") {
        found.extend(quoted(text, skip_space(text, at + 4)));
    }
    for at in words(text, "import") {
        let next = skip_space(text, at + 6);
        if text.get(next) == Some(&b'(') {
            found.extend(quoted(text, skip_space(text, next + 1)));
        } else {
            found.extend(quoted(text, next));
        }
    }
    for at in words(text, "new") {
        let url = skip_space(text, at + 3);
        if !text[url..].starts_with(b"URL") {
            continue;
        }
        let open = skip_space(text, url + 3);
        if text.get(open) != Some(&b'(') {
            continue;
        }
        let Some(literal) = quoted(text, skip_space(text, open + 1)) else {
            continue;
        };
        let comma = skip_space(text, literal.end + 1);
        if text.get(comma) == Some(&b',')
            && text[skip_space(text, comma + 1)..].starts_with(b"import.meta.url")
        {
            found.push(literal);
        }
    }
    found
}

/// Literal ranges in a style sheet: `url(…)` (quoted or not) and `@import '…'`.
fn style_literals(text: &[u8]) -> Vec<std::ops::Range<usize>> {
    let mut found = Vec::new();
    for at in words(text, "url") {
        let open = at + 3;
        if text.get(open) != Some(&b'(') {
            continue;
        }
        let inner = skip_space(text, open + 1);
        if let Some(literal) = quoted(text, inner) {
            found.push(literal);
        } else if let Some(length) = text[inner..].iter().position(|&byte| byte == b')') {
            let end = inner + text[inner..inner + length].trim_ascii_end().len();
            found.push(inner..end);
        }
    }
    for at in words(text, "@import") {
        found.extend(quoted(text, skip_space(text, at + 7)));
    }
    found
}

/// Literal ranges in HTML: the `src` of `<script>` and the `href` of `<link>` tags.
fn html_literals(text: &[u8]) -> Vec<std::ops::Range<usize>> {
    let lower = text.to_ascii_lowercase();
    let mut found = Vec::new();
    for (tag, attribute) in [("<script", "src"), ("<link", "href")] {
        let mut from = 0;
        while let Some(offset) = find(&lower[from..], tag.as_bytes()) {
            let start = from + offset + tag.len();
            let end = find(&lower[start..], b">").map_or(lower.len(), |end| start + end);
            from = end;
            if lower
                .get(start)
                .is_some_and(|&byte| is_identifier_byte(byte))
            {
                continue;
            }
            for at in words(&lower[start..end], attribute) {
                let equals = skip_space(&lower, start + at + attribute.len());
                if lower.get(equals) == Some(&b'=')
                    && lower[..start + at]
                        .last()
                        .is_some_and(u8::is_ascii_whitespace)
                {
                    found.extend(quoted(text, skip_space(text, equals + 1)));
                }
            }
        }
    }
    found
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack
        .windows(needle.len())
        .position(|window| window == needle)
}

/// The file references in the file at `path` (empty for a type that is not searched), in the
/// order they appear.
///
/// # Errors
/// A reference to a file `files` lacks, or one above the root.
pub fn references(path: &str, content: &[u8], files: &Files) -> Result<Vec<Reference>, AssetError> {
    let literals = match extension(path).as_deref() {
        Some("js" | "mjs") => script_literals(content),
        Some("css") => style_literals(content),
        Some("html" | "htm") => html_literals(content),
        _ => return Ok(Vec::new()),
    };
    let mut found = Vec::new();
    for literal in literals {
        let Ok(text) = std::str::from_utf8(&content[literal.clone()]) else {
            continue;
        };
        let written_length = text.find(['?', '#']).unwrap_or(text.len());
        let written = &text[..written_length];
        if !is_file_reference(written) {
            continue;
        }
        let target = resolve(path, written).ok_or_else(|| AssetError::OutsideRoot {
            from: path.to_owned(),
            reference: written.to_owned(),
        })?;
        if !files.contains_key(&target) {
            return Err(AssetError::MissingReference {
                from: path.to_owned(),
                reference: written.to_owned(),
                target,
            });
        }
        found.push(Reference {
            span: literal.start..literal.start + written_length,
            written: written.to_owned(),
            target,
        });
    }
    found.sort_by_key(|reference| reference.span.start);
    found.dedup_by_key(|reference| reference.span.start);
    Ok(found)
}

/// `content` with each reference to a renamed file pointing at the new name (only the last
/// path segment changes: a hashed file stays in its folder).
fn rewrite(
    content: &[u8],
    references: &[Reference],
    renamed: &BTreeMap<String, String>,
) -> Vec<u8> {
    let mut out = Vec::with_capacity(content.len() + 16 * references.len());
    let mut copied = 0;
    for reference in references {
        let Some(new_path) = renamed.get(&reference.target) else {
            continue;
        };
        let new_name = new_path.rsplit('/').next().unwrap_or(new_path);
        let prefix_length = reference.written.rfind('/').map_or(0, |slash| slash + 1);
        out.extend_from_slice(&content[copied..reference.span.start]);
        out.extend_from_slice(&reference.written.as_bytes()[..prefix_length]);
        out.extend_from_slice(new_name.as_bytes());
        copied = reference.span.end;
    }
    out.extend_from_slice(&content[copied..]);
    out
}

/// Renames every file that [`gets_hashed_name`] to its content-hashed name, leaves first, and
/// rewrites the references in all searched files (kept names included).
///
/// # Errors
/// A reference to a missing file or above the root; hashed files that refer to each other in
/// a circle.
pub fn hash_site(files: &Files) -> Result<Hashed, AssetError> {
    let mut references_of = BTreeMap::new();
    for (path, content) in files {
        if SCANNED_EXTENSIONS.contains(&extension(path).unwrap_or_default().as_str()) {
            references_of.insert(path.clone(), references(path, content, files)?);
        }
    }
    let no_references = Vec::new();
    let refs = |path: &str| references_of.get(path).unwrap_or(&no_references);

    // Leaves first: a hashed file is ready once every hashed file it names is done.
    let mut pending: BTreeSet<&String> =
        files.keys().filter(|path| gets_hashed_name(path)).collect();
    let mut order = Vec::new();
    let mut renamed = BTreeMap::new();
    let mut out = Files::new();
    while !pending.is_empty() {
        let ready: Vec<&String> = pending
            .iter()
            .copied()
            .filter(|path| {
                refs(path).iter().all(|reference| {
                    !gets_hashed_name(&reference.target) || renamed.contains_key(&reference.target)
                })
            })
            .collect();
        if ready.is_empty() {
            return Err(AssetError::Cycle {
                files: pending.into_iter().cloned().collect(),
            });
        }
        for path in ready {
            let content = rewrite(&files[path], refs(path), &renamed);
            let new_path = hashed_name(path, &content);
            out.insert(new_path.clone(), content);
            renamed.insert(path.clone(), new_path);
            order.push(path.clone());
            pending.remove(path);
        }
    }
    for (path, content) in files {
        if !gets_hashed_name(path) {
            out.insert(path.clone(), rewrite(content, refs(path), &renamed));
        }
    }
    Ok(Hashed {
        files: out,
        renamed,
        order,
    })
}

/// Whether the worker precaches the file at `path`: everything the pages may load, not the
/// worker itself, the precompressed copies, the sizes report or the type declarations.
pub fn is_precached(path: &str) -> bool {
    path != SERVICE_WORKER
        && path != "sizes.json"
        && !path.starts_with("types/")
        && !path.ends_with(".gz")
        && !path.ends_with(".br")
        && !path.ends_with(".d.ts")
}

/// The worker's precache list (URLs relative to the worker's folder, which is its scope: `./`
/// for the page, then every precached file) and the deploy's version: a hash over every
/// file's path and content except the worker's, so any change to the site gives a new one.
pub fn precache(files: &Files) -> (Vec<String>, String) {
    let mut urls = vec!["./".to_owned()];
    urls.extend(
        files
            .keys()
            .filter(|path| is_precached(path))
            .map(|path| format!("./{path}")),
    );
    let mut summary = String::new();
    for (path, content) in files {
        if path != SERVICE_WORKER {
            summary.push_str(&format!("{path} {}\n", sha256_hex(content)));
        }
    }
    (urls, sha256_hex(summary.as_bytes())[..16].to_owned())
}

/// Marker of the worker line that gets the deploy's version.
pub const VERSION_MARKER: &str = "__RM501_VERSION__";
/// Marker of the worker line that gets the precache list.
pub const PRECACHE_MARKER: &str = "__RM501_PRECACHE__";

/// `source` (web/sw.js) with the line carrying [`VERSION_MARKER`] replaced by
/// `const VERSION = "<version>";` and the one carrying [`PRECACHE_MARKER`] by
/// `const PRECACHE = [...];`.
///
/// # Errors
/// A marker line is missing.
pub fn fill_service_worker(
    source: &str,
    version: &str,
    urls: &[String],
) -> Result<String, AssetError> {
    let version_line = format!("const VERSION = {};", serde_json::Value::from(version));
    let list = serde_json::to_string(urls).unwrap_or_else(|_| "[]".to_owned());
    let precache_line = format!("const PRECACHE = {list};");
    let mut filled = String::with_capacity(source.len() + list.len());
    let (mut has_version, mut has_precache) = (false, false);
    for line in source.split_inclusive('\n') {
        let newline = if line.ends_with('\n') { "\n" } else { "" };
        if line.contains(VERSION_MARKER) && line.trim_start().starts_with("const VERSION") {
            filled.push_str(&version_line);
            filled.push_str(newline);
            has_version = true;
        } else if line.contains(PRECACHE_MARKER) && line.trim_start().starts_with("const PRECACHE")
        {
            filled.push_str(&precache_line);
            filled.push_str(newline);
            has_precache = true;
        } else {
            filled.push_str(line);
        }
    }
    for (present, marker) in [
        (has_version, VERSION_MARKER),
        (has_precache, PRECACHE_MARKER),
    ] {
        if !present {
            return Err(AssetError::MissingMarker {
                file: SERVICE_WORKER.to_owned(),
                marker: marker.to_owned(),
            });
        }
    }
    Ok(filled)
}

/// Whether the file at `path` gets `.gz` and `.br` copies.
pub fn is_compressed(path: &str) -> bool {
    extension(path).is_some_and(|extension| COMPRESSED_EXTENSIONS.contains(&extension.as_str()))
}

/// gzip, best compression, no file name or time in the header (the same bytes every build).
pub fn gzip(bytes: &[u8]) -> std::io::Result<Vec<u8>> {
    let mut encoder = flate2::GzBuilder::new()
        .mtime(0)
        .write(Vec::new(), flate2::Compression::best());
    encoder.write_all(bytes)?;
    encoder.finish()
}

/// Brotli at quality 11 with a 4 MiB window.
pub fn brotli(bytes: &[u8]) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    {
        let mut encoder = brotli::CompressorWriter::new(&mut out, 64 * 1024, 11, 22);
        encoder.write_all(bytes)?;
        encoder.flush()?;
    }
    Ok(out)
}

/// The bytes a `.gz` file decompresses to.
pub fn gunzip(bytes: &[u8]) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    flate2::read::GzDecoder::new(bytes).read_to_end(&mut out)?;
    Ok(out)
}

/// The bytes a `.br` file decompresses to.
pub fn unbrotli(bytes: &[u8]) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    brotli::Decompressor::new(bytes, 64 * 1024).read_to_end(&mut out)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn site(entries: &[(&str, &str)]) -> Files {
        entries
            .iter()
            .map(|(path, content)| ((*path).to_owned(), content.as_bytes().to_vec()))
            .collect()
    }

    fn text(files: &Files, path: &str) -> String {
        String::from_utf8(files[path].clone()).expect("utf-8")
    }

    /// A site shaped like dist/: page, modules, the loader, a wasm-bindgen bundle.
    fn sample() -> Files {
        site(&[
            (
                "index.html",
                r##"<link rel="icon" href="favicon.svg"><link rel="stylesheet" href="style.css"><script type="module" src="app.js"></script><a href="#top">x</a>"##,
            ),
            ("favicon.svg", "<svg/>"),
            ("style.css", "body { background: url(\"bg.svg\") }"),
            ("bg.svg", "<svg/>"),
            (
                "app.js",
                "/** @typedef {import('./types/handle').TeachboxHandle} H */\n\
                 import { t } from './i18n.js';\nimport { createHandle } from \"./loader.js\";\n\
                 import { registerOffline } from './offline.js';\n",
            ),
            ("i18n.js", "export const t = 1; // texts from the table"),
            (
                "offline.js",
                "const scope = new URL('./', import.meta.url);\n\
                 navigator.serviceWorker.register(new URL('./sw.js', import.meta.url));",
            ),
            ("sw.js", "const VERSION = 'dev'; // __RM501_VERSION__"),
            (
                "loader.js",
                "export const URLS = { a: new URL('./pkg/webgpu/rm501_teachbox.js', import.meta.url).href };\n\
                 const m = await import('./i18n.js');",
            ),
            (
                "pkg/webgpu/rm501_teachbox.js",
                "module_or_path = new URL('rm501_teachbox_bg.wasm', import.meta.url);",
            ),
            ("pkg/webgpu/rm501_teachbox_bg.wasm", "\0asm v1"),
            (
                "rm501-teachbox.js",
                "import { createHandle } from './loader.js';",
            ),
            (
                "examples/slide.html",
                r#"<script type="module" src="../rm501-teachbox.js"></script>"#,
            ),
        ])
    }

    #[test]
    fn finds_each_kind_of_reference() {
        let files = sample();
        let targets = |path: &str| -> Vec<String> {
            references(path, &files[path], &files)
                .expect("references")
                .into_iter()
                .map(|reference| reference.target)
                .collect()
        };
        assert_eq!(
            targets("index.html"),
            ["favicon.svg", "style.css", "app.js"]
        );
        assert_eq!(targets("app.js"), ["i18n.js", "loader.js", "offline.js"]);
        assert_eq!(targets("offline.js"), ["sw.js"]);
        assert_eq!(
            targets("loader.js"),
            ["pkg/webgpu/rm501_teachbox.js", "i18n.js"]
        );
        assert_eq!(
            targets("pkg/webgpu/rm501_teachbox.js"),
            ["pkg/webgpu/rm501_teachbox_bg.wasm"]
        );
        assert_eq!(targets("style.css"), ["bg.svg"]);
        assert_eq!(targets("examples/slide.html"), ["rm501-teachbox.js"]);
        assert_eq!(
            targets("pkg/webgpu/rm501_teachbox_bg.wasm"),
            Vec::<String>::new()
        );
    }

    #[test]
    fn references_that_are_no_files_are_skipped() {
        let files = site(&[(
            "a.js",
            "// from the start\nimport x from 'bare-module';\nconst u = new URL('https://x.org/a.js', import.meta.url);\n\
             const d = new URL('data:text/javascript,1.js', import.meta.url);\nconst s = new URL('/abs.js', import.meta.url);\n\
             const q = new URL('./b.js?v=1', location.href); import('./types/handle');",
        )]);
        assert_eq!(references("a.js", &files["a.js"], &files), Ok(Vec::new()));
    }

    #[test]
    fn a_reference_to_a_missing_file_names_both_files() {
        let files = site(&[(
            "pkg/glue.js",
            "new URL('../lost/x_bg.wasm', import.meta.url)",
        )]);
        let error = hash_site(&files).expect_err("a missing file");
        assert_eq!(
            error,
            AssetError::MissingReference {
                from: "pkg/glue.js".to_owned(),
                reference: "../lost/x_bg.wasm".to_owned(),
                target: "lost/x_bg.wasm".to_owned(),
            }
        );
        let message = error.to_string();
        assert!(
            message.contains("pkg/glue.js") && message.contains("lost/x_bg.wasm"),
            "{message}"
        );

        let outside = site(&[("a.js", "import './../../etc.js';")]);
        assert!(matches!(
            hash_site(&outside),
            Err(AssetError::OutsideRoot { .. })
        ));
    }

    #[test]
    fn hashes_every_asset_and_keeps_the_linked_names() {
        let hashed = hash_site(&sample()).expect("hash");
        for path in [
            "index.html",
            "rm501-teachbox.js",
            "sw.js",
            "examples/slide.html",
            "favicon.svg",
            "bg.svg",
        ] {
            assert!(hashed.files.contains_key(path), "{path} keeps its name");
            assert!(!hashed.renamed.contains_key(path), "{path}");
        }
        for path in [
            "app.js",
            "i18n.js",
            "offline.js",
            "loader.js",
            "style.css",
            "pkg/webgpu/rm501_teachbox.js",
            "pkg/webgpu/rm501_teachbox_bg.wasm",
        ] {
            let new_path = &hashed.renamed[path];
            assert!(has_content_hash(new_path), "{path} → {new_path}");
            assert!(hashed.files.contains_key(new_path));
            assert!(!hashed.files.contains_key(path), "{path} is gone");
            assert_eq!(
                new_path,
                &hashed_name(path, &hashed.files[new_path]),
                "hash over the written bytes"
            );
        }
        let wasm = &hashed.renamed["pkg/webgpu/rm501_teachbox_bg.wasm"];
        assert!(
            wasm.starts_with("pkg/webgpu/rm501_teachbox_bg-") && wasm.ends_with(".wasm"),
            "{wasm}"
        );

        let glue = text(
            &hashed.files,
            &hashed.renamed["pkg/webgpu/rm501_teachbox.js"],
        );
        let wasm_name = wasm.rsplit('/').next().expect("name");
        assert_eq!(
            glue,
            format!("module_or_path = new URL('{wasm_name}', import.meta.url);")
        );
        let index = text(&hashed.files, "index.html");
        assert!(
            index.contains(&format!("src=\"{}\"", hashed.renamed["app.js"])),
            "{index}"
        );
        assert!(
            index.contains("href=\"favicon.svg\"") && index.contains("href=\"#top\""),
            "{index}"
        );
        let element = text(&hashed.files, "rm501-teachbox.js");
        assert!(
            element.contains(&format!("'./{}'", hashed.renamed["loader.js"])),
            "{element}"
        );
        let offline = text(&hashed.files, &hashed.renamed["offline.js"]);
        assert!(
            offline.contains("new URL('./sw.js', import.meta.url)"),
            "{offline}"
        );
        let app = text(&hashed.files, &hashed.renamed["app.js"]);
        assert!(
            app.contains("import('./types/handle')"),
            "a JSDoc type stays: {app}"
        );
        assert!(
            hashed.files["sw.js"] == sample()["sw.js"],
            "the worker keeps its content here"
        );
    }

    #[test]
    fn leaves_come_first_and_a_leaf_change_reaches_every_referrer() {
        let files = sample();
        let hashed = hash_site(&files).expect("hash");
        let position = |path: &str| hashed.order.iter().position(|p| p == path).expect(path);
        assert!(
            position("pkg/webgpu/rm501_teachbox_bg.wasm")
                < position("pkg/webgpu/rm501_teachbox.js")
        );
        assert!(position("pkg/webgpu/rm501_teachbox.js") < position("loader.js"));
        assert!(position("loader.js") < position("app.js"));
        assert!(position("i18n.js") < position("loader.js"));

        let mut changed = files.clone();
        changed.insert(
            "pkg/webgpu/rm501_teachbox_bg.wasm".to_owned(),
            b"\0asm v2".to_vec(),
        );
        let rehashed = hash_site(&changed).expect("hash");
        for path in [
            "pkg/webgpu/rm501_teachbox_bg.wasm",
            "pkg/webgpu/rm501_teachbox.js",
            "loader.js",
            "app.js",
        ] {
            assert_ne!(
                hashed.renamed[path], rehashed.renamed[path],
                "{path} follows the wasm"
            );
        }
        for path in ["i18n.js", "style.css", "offline.js"] {
            assert_eq!(
                hashed.renamed[path], rehashed.renamed[path],
                "{path} does not name the wasm"
            );
        }
        assert_ne!(hashed.files["index.html"], rehashed.files["index.html"]);
    }

    #[test]
    fn hashed_files_in_a_circle_are_an_error() {
        let files = site(&[
            ("a.js", "import './b.js';"),
            ("b.js", "import './a.js';"),
            ("c.js", ""),
        ]);
        assert_eq!(
            hash_site(&files).expect_err("a circle"),
            AssetError::Cycle {
                files: vec!["a.js".to_owned(), "b.js".to_owned()]
            }
        );
    }

    #[test]
    fn content_hash_names() {
        assert_eq!(
            hashed_name("pkg/a_bg.wasm", b"x").len(),
            "pkg/a_bg-.wasm".len() + HASH_DIGITS
        );
        assert!(has_content_hash(
            "pkg/webgl/rm501_teachbox_bg-3f9a1c2e.wasm"
        ));
        assert!(has_content_hash("app-1a2b3c4d5e.js"));
        assert!(
            !has_content_hash("app-1a2b3c4.js"),
            "seven digits are too few"
        );
        assert!(!has_content_hash("rm501-teachbox.js"));
        assert!(
            !has_content_hash("logo-1a2b3c4d5e.svg"),
            "only hashed file types"
        );
        assert!(
            !has_content_hash("app-1a2b3c4d5e.js.br"),
            "a compressed copy is no asset"
        );
        assert!(!has_content_hash("app-1A2B3C4D5E.js"), "lower case only");
        assert!(keeps_name("examples/slides.js") && !gets_hashed_name("examples/slides.js"));
        assert!(!gets_hashed_name("favicon.svg") && gets_hashed_name("pkg/x.wasm"));
    }

    #[test]
    fn the_worker_gets_its_version_and_precache_list() {
        let hashed = hash_site(&sample()).expect("hash");
        let mut files = hashed.files.clone();
        files.insert("sizes.json".to_owned(), b"{}".to_vec());
        files.insert("app-0123456789.js.gz".to_owned(), b"".to_vec());
        files.insert("types/handle.d.ts".to_owned(), b"".to_vec());
        let (urls, version) = precache(&files);
        assert_eq!(urls[0], "./");
        assert!(urls.contains(&"./index.html".to_owned()));
        assert!(urls.contains(&format!(
            "./{}",
            hashed.renamed["pkg/webgpu/rm501_teachbox_bg.wasm"]
        )));
        for left_out in [
            "./sw.js",
            "./sizes.json",
            "./app-0123456789.js.gz",
            "./types/handle.d.ts",
        ] {
            assert!(!urls.contains(&left_out.to_owned()), "{left_out}");
        }
        assert_eq!(version.len(), 16);

        let mut worker_only = files.clone();
        worker_only.insert("sw.js".to_owned(), b"changed".to_vec());
        assert_eq!(
            precache(&worker_only).1,
            version,
            "the worker's own text is not in its version"
        );
        files.insert("index.html".to_owned(), b"<p>new deploy</p>".to_vec());
        assert_ne!(
            precache(&files).1,
            version,
            "a changed page is a new version"
        );

        let source = "// head\nconst VERSION = 'dev'; // __RM501_VERSION__\nconst PRECACHE = []; // __RM501_PRECACHE__\nself.x = 1;\n";
        let filled = fill_service_worker(
            source,
            "abc",
            &["./".to_owned(), "./a-0123456789.js".to_owned()],
        )
        .expect("fill");
        assert_eq!(
            filled,
            "// head\nconst VERSION = \"abc\";\nconst PRECACHE = [\"./\",\"./a-0123456789.js\"];\nself.x = 1;\n"
        );
        assert_eq!(
            fill_service_worker("const VERSION = 'dev'; // __RM501_VERSION__\n", "abc", &[]),
            Err(AssetError::MissingMarker {
                file: "sw.js".to_owned(),
                marker: PRECACHE_MARKER.to_owned()
            })
        );
    }

    #[test]
    fn compressed_copies_decompress_to_the_same_bytes() {
        let mut bytes = Vec::new();
        for i in 0..20_000u32 {
            bytes.extend_from_slice(&(i.wrapping_mul(2_654_435_761) >> 20).to_le_bytes());
        }
        bytes.extend_from_slice("wasm-bindgen glue ".repeat(500).as_bytes());
        let gz = gzip(&bytes).expect("gzip");
        let br = brotli(&bytes).expect("brotli");
        assert!(gz.len() < bytes.len() && br.len() < bytes.len());
        assert_eq!(gunzip(&gz).expect("gunzip"), bytes);
        assert_eq!(unbrotli(&br).expect("unbrotli"), bytes);
        assert_eq!(
            gzip(&bytes).expect("gzip"),
            gz,
            "the same bytes every build"
        );
        assert!(is_compressed("a.wasm") && is_compressed("index.html") && !is_compressed("a.png"));
    }
}
