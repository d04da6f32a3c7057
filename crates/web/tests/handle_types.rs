//! The page's type declaration of the handle (`web/types/handle.d.ts`, hand-written) names every
//! method the Rust handle exports to JS (`#[wasm_bindgen(js_class = Teachbox)]`), and no method
//! the handle does not have — so the page's type check (`tsc` in `cargo xtask test`) checks
//! calls against the real API. Native: it reads the sources.
#![cfg(not(target_arch = "wasm32"))]

use std::collections::BTreeSet;

fn read(path: &str) -> String {
    let full = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{}: {e}", full.display()))
}

/// The JS names of the exported handle's methods and getters.
fn exported() -> BTreeSet<String> {
    let source = read("src/lib.rs");
    let start = source
        .find("#[wasm_bindgen(js_class = Teachbox)]")
        .expect("the exported impl block");
    let block = &source[start..];
    let end = block.find("\n}\n").expect("end of the impl block");
    let mut names = BTreeSet::new();
    let mut js_name: Option<String> = None;
    for line in block[..end].lines().map(str::trim) {
        if let Some(rest) = line.strip_prefix("#[wasm_bindgen(js_name = ") {
            js_name = Some(rest.trim_end_matches(")]").to_string());
        } else if let Some(rest) = line
            .strip_prefix("pub async fn ")
            .or_else(|| line.strip_prefix("pub fn "))
        {
            let rust_name = rest.split(['(', '<']).next().unwrap_or_default();
            names.insert(js_name.take().unwrap_or_else(|| rust_name.to_string()));
        }
    }
    // wasm-bindgen adds `free()` to every exported struct.
    names.insert("free".to_string());
    names
}

/// The names declared in the `Teachbox` interface (or class) of handle.d.ts.
fn declared() -> BTreeSet<String> {
    let source = read("../../web/types/handle.d.ts");
    let start = source
        .find("interface TeachboxHandle")
        .or_else(|| source.find("class Teachbox"))
        .expect("handle.d.ts declares interface TeachboxHandle");
    let body_start = start + source[start..].find('{').expect("a body");
    let mut depth = 0;
    let mut body_end = body_start;
    for (i, c) in source[body_start..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    body_end = body_start + i;
                    break;
                }
            }
            _ => {}
        }
    }
    let body = &source[body_start + 1..body_end];
    body.lines()
        .map(str::trim)
        .filter(|l| !l.starts_with("//") && !l.starts_with('*') && !l.starts_with("/*"))
        .filter_map(|l| {
            let l = l
                .trim_start_matches("readonly ")
                .trim_start_matches("static ");
            let name: String = l
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let next = l[name.len()..].trim_start().chars().next();
            (!name.is_empty() && matches!(next, Some('(' | ':' | '?'))).then_some(name)
        })
        .collect()
}

#[test]
fn handle_declaration_matches_the_exported_methods() {
    let exported = exported();
    assert!(
        exported.len() >= 25,
        "only {} exported methods found: {exported:?}",
        exported.len()
    );
    let mut declared = declared();
    // The constructor (`Teachbox.create(canvas)`) is static: declared on the class's type.
    let source = read("../../web/types/handle.d.ts");
    if source.contains("create(canvas") {
        declared.insert("create".to_string());
    }
    let missing: Vec<_> = exported.difference(&declared).collect();
    let extra: Vec<_> = declared.difference(&exported).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "web/types/handle.d.ts and the Rust handle differ: not declared {missing:?}, declared but not exported {extra:?}"
    );
}
