//! `cargo xtask size`: where the bytes of the WebGPU bundle are.
//!
//! Builds the WebGPU bundle as `cargo xtask dist` does (`cargo rustc` → `wasm-bindgen` →
//! `wasm-opt -Oz`), but keeps the function names (`wasm-opt -g`) in a copy under
//! `target/size/`, reads the module's code, data and name sections, and prints the code by crate
//! (the first path segment of each function's name) with the largest functions. Each group's
//! gzip figure is its function bodies compressed on their own (so the groups do not add up to
//! the bundle's gzip size, which `dist/sizes.json` gives). Issue 8's budget: ARCHITECTURE
//! "Bundle size". wasm-bindgen's export shims (`teachbox_frame externref shim`) carry the
//! handle's methods inlined into them, so their group is mostly our adapter's and core's code.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::{Result, assets, dist, process, setup};

/// One function of the module: its name from the name section ("?" without one) and its body.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Function {
    pub name: String,
    pub body_bytes: usize,
    body: Vec<u8>,
}

/// What `size` reads of a module.
#[derive(Debug, Default)]
pub struct Module {
    /// The defined functions (imports have no body), in index order.
    pub functions: Vec<Function>,
    /// The data section's payload (string literals, tables, the state's JSON keys).
    pub data: Vec<u8>,
    /// Every section's id and payload length, in order.
    pub sections: Vec<(u8, usize)>,
}

/// Builds the named WebGPU bundle and prints the report: `top` groups and functions.
pub fn run(top: usize) -> Result<()> {
    setup::run()?;
    println!("== size");
    let wasm_bindgen = setup::wasm_bindgen()?;
    let wasm_opt = setup::wasm_opt()?;
    let target = PathBuf::from(setup::metadata()?.target_directory);
    let wasm = dist::cargo_output(&target);
    let out_dir = target.join("size").join(dist::VARIANTS[0].name);
    let bg_wasm = dist::build_variant(dist::VARIANTS[0], &wasm_bindgen, &wasm, &out_dir)?;
    let named = out_dir.join("named.wasm");
    process::run(
        std::process::Command::new(&wasm_opt)
            .args(["-Oz", "-g"])
            .args(dist::WASM_OPT_FEATURES)
            .arg(&bg_wasm)
            .arg("-o")
            .arg(&named),
    )?;
    let bytes = std::fs::read(&named)?;
    let module = parse(&bytes).map_err(|error| format!("{}: {error}", named.display()))?;
    print!("{}", report(&module, top)?);
    println!(
        "size: the named module is {} (its names add bytes the bundle does not have)",
        named.display()
    );
    Ok(())
}

/// The report: code by group, the largest functions, the data section.
pub fn report(module: &Module, top: usize) -> Result<String> {
    use std::fmt::Write as _;
    let mut groups: BTreeMap<String, (usize, Vec<u8>)> = BTreeMap::new();
    for function in &module.functions {
        let entry = groups.entry(group_of(&function.name)).or_default();
        entry.0 += function.body_bytes;
        entry.1.extend_from_slice(&function.body);
    }
    let code_bytes: usize = module.functions.iter().map(|f| f.body_bytes).sum();
    let mut rows: Vec<(String, usize, usize)> = groups
        .into_iter()
        .map(|(name, (bytes, bodies))| Ok((name, bytes, assets::gzip(&bodies)?.len())))
        .collect::<Result<_>>()?;
    rows.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    let mut out = String::new();
    writeln!(
        out,
        "code: {} functions, {code_bytes} B; data: {} B ({} B gzip alone)",
        module.functions.len(),
        module.data.len(),
        assets::gzip(&module.data)?.len()
    )?;
    writeln!(
        out,
        "{:>9} {:>6} {:>10}  group (the name's first path segment)",
        "bytes", "share", "gzip alone"
    )?;
    for (name, bytes, gzip) in rows.iter().take(top) {
        let share = 100.0 * *bytes as f64 / code_bytes.max(1) as f64;
        writeln!(out, "{bytes:>9} {share:>5.1}% {gzip:>10}  {name}")?;
    }
    let mut largest: Vec<&Function> = module.functions.iter().collect();
    largest.sort_by(|a, b| {
        b.body_bytes
            .cmp(&a.body_bytes)
            .then_with(|| a.name.cmp(&b.name))
    });
    writeln!(out, "largest functions:")?;
    for function in largest.into_iter().take(top) {
        let name: String = function.name.chars().take(110).collect();
        writeln!(out, "{:>9}  {name}", function.body_bytes)?;
    }
    Ok(out)
}

/// The group of a function: its crate (the name's first path segment, without the `[hash]`
/// rustc adds to std's crates), the type's crate for `<T as Trait>` impls of a primitive, and
/// one group for wasm-bindgen's exports and glue.
pub fn group_of(name: &str) -> String {
    if name.ends_with(" externref shim")
        || name.starts_with("__wbg")
        || name.starts_with("__wbindgen")
        || name.starts_with("__externref")
    {
        return "wasm-bindgen exports and glue".to_owned();
    }
    let trimmed = name.trim_start_matches('<');
    let first = trimmed.split("::").next().unwrap_or(trimmed);
    let first = first.rsplit(" as ").next().unwrap_or(first);
    let first = first.split('[').next().unwrap_or(first);
    let first = first
        .split('<')
        .next()
        .unwrap_or(first)
        .trim_end_matches('>')
        .trim();
    if first.is_empty() {
        "?".to_owned()
    } else {
        first.to_owned()
    }
}

/// Reads a wasm module's sections: the function imports (to number the functions), the code
/// bodies, the data payload and the function names of the `name` custom section.
pub fn parse(bytes: &[u8]) -> Result<Module, String> {
    if bytes.get(..8) != Some(b"\0asm\x01\0\0\0".as_slice()) {
        return Err("not a wasm module (version 1)".to_owned());
    }
    let mut module = Module::default();
    let mut imported_functions = 0usize;
    let mut bodies = Vec::new();
    let mut names: BTreeMap<usize, String> = BTreeMap::new();
    let mut reader = Reader { bytes, at: 8 };
    while reader.at < bytes.len() {
        let id = reader.byte()?;
        let size = reader.leb()?;
        let payload = reader.take(size)?;
        module.sections.push((id, size));
        let mut section = Reader {
            bytes: payload,
            at: 0,
        };
        match id {
            2 => imported_functions = count_function_imports(&mut section)?,
            10 => {
                for _ in 0..section.leb()? {
                    let length = section.leb()?;
                    bodies.push(section.take(length)?.to_vec());
                }
            }
            11 => module.data = payload.to_vec(),
            0 => {
                let length = section.leb()?;
                if section.take(length)? == b"name" {
                    read_function_names(&mut section, &mut names)?;
                }
            }
            _ => {}
        }
    }
    module.functions = bodies
        .into_iter()
        .enumerate()
        .map(|(k, body)| Function {
            name: names
                .remove(&(imported_functions + k))
                .unwrap_or_else(|| "?".to_owned()),
            body_bytes: body.len(),
            body,
        })
        .collect();
    Ok(module)
}

fn count_function_imports(section: &mut Reader) -> Result<usize, String> {
    let mut functions = 0;
    for _ in 0..section.leb()? {
        for _ in 0..2 {
            let length = section.leb()?;
            section.take(length)?;
        }
        match section.byte()? {
            0 => {
                section.leb()?;
                functions += 1;
            }
            1 => {
                section.byte()?;
                section.limits()?;
            }
            2 => section.limits()?,
            3 => {
                section.byte()?;
                section.byte()?;
            }
            4 => {
                section.byte()?;
                section.leb()?;
            }
            kind => return Err(format!("unknown import kind {kind}")),
        }
    }
    Ok(functions)
}

fn read_function_names(
    section: &mut Reader,
    names: &mut BTreeMap<usize, String>,
) -> Result<(), String> {
    while section.at < section.bytes.len() {
        let id = section.byte()?;
        let size = section.leb()?;
        let payload = section.take(size)?;
        if id != 1 {
            continue;
        }
        let mut map = Reader {
            bytes: payload,
            at: 0,
        };
        for _ in 0..map.leb()? {
            let index = map.leb()?;
            let length = map.leb()?;
            let name = String::from_utf8_lossy(map.take(length)?).into_owned();
            names.insert(index, name);
        }
    }
    Ok(())
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn byte(&mut self) -> Result<u8, String> {
        let byte = *self
            .bytes
            .get(self.at)
            .ok_or("unexpected end of the module")?;
        self.at += 1;
        Ok(byte)
    }

    /// An unsigned LEB128 number (at most 64 bits).
    fn leb(&mut self) -> Result<usize, String> {
        let mut value: u64 = 0;
        for shift in (0..64).step_by(7) {
            let byte = self.byte()?;
            value |= u64::from(byte & 0x7f) << shift;
            if byte & 0x80 == 0 {
                return usize::try_from(value).map_err(|_| "a number too large".to_owned());
            }
        }
        Err("a LEB128 number longer than 64 bits".to_owned())
    }

    fn take(&mut self, length: usize) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(length)
            .filter(|&end| end <= self.bytes.len());
        let end = end.ok_or("a length beyond the end of the module")?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn limits(&mut self) -> Result<(), String> {
        let flags = self.leb()?;
        self.leb()?;
        if flags & 1 == 1 {
            self.leb()?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(id: u8, payload: &[u8]) -> Vec<u8> {
        let mut out = vec![id, u8::try_from(payload.len()).unwrap()];
        out.extend_from_slice(payload);
        out
    }

    fn name(text: &str) -> Vec<u8> {
        let mut out = vec![u8::try_from(text.len()).unwrap()];
        out.extend_from_slice(text.as_bytes());
        out
    }

    /// One imported function, two defined ones (bodies of 2 and 4 bytes), a data segment, and
    /// names for the defined functions only.
    fn module() -> Vec<u8> {
        let mut bytes = b"\0asm\x01\0\0\0".to_vec();
        bytes.extend(section(1, &[1, 0x60, 0, 0]));
        let mut imports = vec![2];
        imports.extend(name("env"));
        imports.extend(name("f"));
        imports.extend([0, 0]);
        imports.extend(name("env"));
        imports.extend(name("memory"));
        imports.extend([2, 0, 1]);
        bytes.extend(section(2, &imports));
        bytes.extend(section(3, &[2, 0, 0]));
        bytes.extend(section(10, &[2, 2, 0, 0x0b, 4, 0, 0x01, 0x01, 0x0b]));
        bytes.extend(section(11, &[1, 0, 0x41, 0, 0x0b, 3, b'a', b'b', b'c']));
        let mut function_names = vec![2, 1];
        function_names.extend(name("rm501_teachbox::a"));
        function_names.push(2);
        function_names.extend(name("<f64 as core[c5930c85]::fmt::Display>::fmt"));
        let mut custom = name("name");
        custom.push(1);
        custom.push(u8::try_from(function_names.len()).unwrap());
        custom.extend(function_names);
        bytes.extend(section(0, &custom));
        bytes
    }

    #[test]
    fn reads_bodies_names_past_the_imports_and_the_data() {
        let parsed = parse(&module()).unwrap();
        let functions: Vec<(&str, usize)> = parsed
            .functions
            .iter()
            .map(|f| (f.name.as_str(), f.body_bytes))
            .collect();
        assert_eq!(
            functions,
            [
                ("rm501_teachbox::a", 2),
                ("<f64 as core[c5930c85]::fmt::Display>::fmt", 4)
            ]
        );
        assert_eq!(parsed.data.len(), 9);
        assert_eq!(
            parsed.sections.iter().map(|s| s.0).collect::<Vec<_>>(),
            [1, 2, 3, 10, 11, 0]
        );
        let text = report(&parsed, 10).unwrap();
        assert!(
            text.starts_with("code: 2 functions, 6 B; data: 9 B"),
            "{text}"
        );
        assert!(
            text.contains("  core\n") && text.contains("  rm501_teachbox\n"),
            "{text}"
        );
    }

    #[test]
    fn refuses_what_is_not_a_module_or_is_cut_short() {
        assert!(parse(b"\0asm\x02\0\0\0").is_err());
        let mut cut = module();
        cut.truncate(cut.len() - 3);
        assert!(parse(&cut).is_err());
    }

    #[test]
    fn groups_by_crate() {
        for (name, group) in [
            (
                "rm501_teachbox::teachbox::Teachbox::apply::h89af",
                "rm501_teachbox",
            ),
            (
                "<rm501_teachbox::refusal::Refusal as core::clone::Clone>::clone::h3",
                "rm501_teachbox",
            ),
            (
                "core[c5930c85a12de822]::num::flt2dec::strategy::dragon::format_exact",
                "core",
            ),
            ("<f64 as core[c5930c85a12de822]::fmt::Display>::fmt", "core"),
            (
                "<dlmalloc[e24a27700634d609]::dlmalloc::Dlmalloc<dlmalloc::sys::System>>::malloc",
                "dlmalloc",
            ),
            (
                "teachbox_frame externref shim",
                "wasm-bindgen exports and glue",
            ),
            ("__wbindgen_malloc", "wasm-bindgen exports and glue"),
            ("<T as alloc::string::ToString>::to_string", "alloc"),
            ("<char>::escape_debug_ext", "char"),
            ("", "?"),
        ] {
            assert_eq!(group_of(name), group, "{name}");
        }
    }
}
