//! Tidy checks that keep the tree honest: module docs on every Rust file, no ignored tests,
//! every seed equation cited in the code derived somewhere in the docs, every study id the
//! docs name registered in `cargo xtask verify`, no control characters in the text, and the
//! invariants of `ARCHITECTURE.md` a test can keep: short library files, no import circle
//! inside sph-core, one body per formula, the crates' layering, no file I/O and no
//! process-global switches in the libraries.

use sph_tests::{files_with_ext, workspace_root};
use std::collections::BTreeSet;

fn rust_files() -> Vec<std::path::PathBuf> {
    let root = workspace_root();
    let mut v = Vec::new();
    for d in ["crates", "xtask", "tests"] {
        v.extend(files_with_ext(&root.join(d), ".rs"));
    }
    v
}

#[test]
fn every_rust_file_has_a_module_doc() {
    let mut missing = Vec::new();
    for f in rust_files() {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        let first = text.lines().map(str::trim).find(|l| !l.is_empty()).unwrap_or("");
        if !(first.starts_with("//!") || first.starts_with("#![doc")) {
            missing.push(f.display().to_string());
        }
    }
    assert!(missing.is_empty(), "files without a `//!` module doc: {missing:#?}");
}

#[test]
fn no_ignored_tests_or_placeholders() {
    let ignore = ["#[", "ignore]"].concat();
    let todo = ["todo", "!("].concat();
    let unimpl = ["unimplemented", "!("].concat();
    let mut bad = Vec::new();
    for f in rust_files() {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        for (k, line) in text.lines().enumerate() {
            if line.contains(&ignore) || line.contains(&todo) || line.contains(&unimpl) {
                bad.push(format!("{}:{}: {}", f.display(), k + 1, line.trim()));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// Equation numbers after "eq." / "eqs." (lists with commas, "and", ranges with – or -).
fn equation_numbers(text: &str) -> BTreeSet<u32> {
    let mut out = BTreeSet::new();
    let bytes: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i + 3 < bytes.len() {
        let is_eq = bytes[i] == 'e' && bytes[i + 1] == 'q' && (i == 0 || !bytes[i - 1].is_alphanumeric());
        if !is_eq {
            i += 1;
            continue;
        }
        let mut j = i + 2;
        if j < bytes.len() && bytes[j] == 's' {
            j += 1;
        }
        if j >= bytes.len() || bytes[j] != '.' {
            i += 1;
            continue;
        }
        j += 1;
        // Parse "N", "N–M", "N, M", "N and M", "N/M".
        let mut last: Option<u32> = None;
        let mut range = false;
        loop {
            while j < bytes.len() && bytes[j] == ' ' {
                j += 1;
            }
            let start = j;
            while j < bytes.len() && bytes[j].is_ascii_digit() {
                j += 1;
            }
            if start == j {
                break;
            }
            let n: u32 = bytes[start..j].iter().collect::<String>().parse().unwrap_or(0);
            match (range, last) {
                (true, Some(a)) if n >= a && n - a < 60 => out.extend(a..=n),
                _ => {
                    out.insert(n);
                }
            }
            last = Some(n);
            range = false;
            let rest: String = bytes[j..bytes.len().min(j + 5)].iter().collect();
            if rest.starts_with('–') || rest.starts_with('-') {
                range = true;
                j += 1;
            } else if rest.starts_with(", ") || rest.starts_with('/') {
                j += 1;
            } else if rest.starts_with(" and ") {
                j += 4;
            } else {
                break;
            }
        }
        i = j.max(i + 1);
    }
    out
}

#[test]
fn equation_parser_reads_lists_and_ranges() {
    let s = equation_numbers("seed eqs. 80–88 and eq. 16, eqs. 42, 46 and 50; eq. 124/129");
    for n in [80, 84, 88, 16, 42, 46, 50, 124, 129] {
        assert!(s.contains(&n), "{n} missing from {s:?}");
    }
    assert!(!s.contains(&79));
}

fn docs_text() -> String {
    let root = workspace_root();
    files_with_ext(&root.join("docs"), ".md").iter().map(|f| std::fs::read_to_string(f).unwrap_or_default()).collect()
}

#[test]
fn every_seed_equation_cited_in_code_appears_in_the_docs() {
    let docs = docs_text();
    assert!(!docs.is_empty(), "docs/ has no pages");
    let in_docs = equation_numbers(&docs);
    let mut missing = BTreeSet::new();
    for f in rust_files() {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        for line in text.lines().filter(|l| l.contains("seed") || l.contains("errata")) {
            for n in equation_numbers(line) {
                if !in_docs.contains(&n) {
                    missing.insert((n, f.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()));
                }
            }
        }
    }
    assert!(missing.is_empty(), "seed equations cited in code but absent from docs/: {missing:?}");
}

fn registered_study_ids() -> BTreeSet<String> {
    let root = workspace_root();
    let mut ids = BTreeSet::new();
    for f in files_with_ext(&root.join("xtask/src/studies"), ".rs") {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        for line in text.lines() {
            if let Some(id) = line.trim().strip_prefix("id: \"").and_then(|rest| rest.split('"').next()) {
                ids.insert(id.to_string());
            }
        }
    }
    ids
}

#[test]
fn every_study_id_named_in_the_docs_exists() {
    let ids = registered_study_ids();
    assert!(ids.contains("core/sod"), "study registry not found: {ids:?}");
    let docs = docs_text();
    let mut unknown = BTreeSet::new();
    for prefix in ["core/", "walls/", "axisym/", "solids/"] {
        let mut rest = docs.as_str();
        while let Some(k) = rest.find(prefix) {
            let before = rest[..k].chars().next_back();
            let tail = &rest[k..];
            let end = tail.find(|c: char| !(c.is_ascii_alphanumeric() || c == '/' || c == '-')).unwrap_or(tail.len());
            let id = tail[..end].trim_end_matches('-');
            // Only backticked ids count as study references (paths like crates/sph-core/ do not).
            if before == Some('`') && id.len() > prefix.len() && !ids.contains(id) {
                unknown.insert(id.to_string());
            }
            rest = &tail[end.max(1)..];
        }
    }
    assert!(unknown.is_empty(), "study ids named in docs/ but not registered: {unknown:?}");
}

/// Regression: two docs sections written through a script lost their TeX backslashes to
/// string escapes (`\frac` → form feed + "rac", `\rho` → carriage return + "ho", `\times` →
/// tab + "imes", `\nabla` → a line break + "abla"); the pages built and linked, but the maths
/// rendered as garbage. No text file may hold a control character other than the line break,
/// and no docs line may start with what a swallowed escape leaves.
#[test]
fn no_control_characters_or_swallowed_tex_escapes() {
    let root = workspace_root();
    let mut files = rust_files();
    files.extend(files_with_ext(&root.join("docs"), ".md"));
    for f in ["README.md", "ARCHITECTURE.md"] {
        files.push(root.join(f));
    }
    let leftovers = ["abla", "rac{", "ight)", "ight]", "ight.", "ho_", "imes", "ext{", "heta", "au_"];
    let mut bad = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_default();
        for (k, line) in text.split('\n').enumerate() {
            if let Some(c) = line.chars().find(|c| c.is_control()) {
                bad.push(format!("{}:{}: control character {:?}", f.display(), k + 1, c));
            }
            if f.extension().is_some_and(|e| e == "md") && leftovers.iter().any(|l| line.starts_with(l)) {
                bad.push(format!("{}:{}: starts like a swallowed TeX escape: {line}", f.display(), k + 1));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// Regression guard for the 9-minute test build (2026-12-18): the pair pass chose the
/// once-pass by a run-time `match`, so every scene compiled it, two AVX copies of it, even
/// where the kernel (the ring kernel) or the terms (one-sided) rule it out; the sph-axisym
/// conservation test binary took 533 s to build, and 3 s once the choice was a constant.
/// The call must stay under the constant condition that codegen folds.
#[test]
fn the_once_pass_is_compiled_only_where_it_can_run() {
    let solver = std::fs::read_to_string(workspace_root().join("crates/sph-core/src/solver/pair_pass.rs")).unwrap();
    let guard = "if const { T::TWO_SIDED && (K::ANTISYMMETRIC || T::BOTH_READS_GRAD_J) }\n        && let Some(scratch) = once\n    {";
    let call = "pairs_once(nb,";
    let (at_guard, at_call) = (solver.find(guard), solver.find(call));
    assert!(
        matches!((at_guard, at_call), (Some(g), Some(c)) if g < c && !solver[g..c].contains("\n    }\n")),
        "pair_pass.rs: the call `{call}` must sit inside `{guard}` (found the guard at {at_guard:?}, the call at {at_call:?})"
    );
    assert_eq!(solver.matches(call).count(), 1, "pair_pass.rs: one call of the once-pass");
}

/// The library crates' source files (the three crates users pull in).
fn library_files() -> Vec<std::path::PathBuf> {
    let root = workspace_root();
    ["sph-core", "sph-walls", "sph-axisym"]
        .iter()
        .flat_map(|c| files_with_ext(&root.join("crates").join(c).join("src"), ".rs"))
        .collect()
}

/// The lines of `text` that are code: not comments, not doc comments.
fn code_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().filter(|(_, l)| !l.trim_start().starts_with("//")).map(|(k, l)| (k + 1, l))
}

/// Small modules: no source file of the library crates over 600 lines, but for generated
/// tables (`tables.rs`, written by a generator, not by hand).
#[test]
fn library_files_stay_short() {
    let long: Vec<String> = library_files()
        .into_iter()
        .filter(|f| f.file_name().is_some_and(|n| n != "tables.rs"))
        .filter_map(|f| {
            let n = std::fs::read_to_string(&f).unwrap_or_default().lines().count();
            (n > 600).then(|| format!("{}: {n} lines", f.display()))
        })
        .collect();
    assert!(long.is_empty(), "split these files by stage or concern: {long:#?}");
}

/// The top-level module of sph-core that a file under `src/` belongs to (`None` for the
/// crate root).
fn core_module(src: &std::path::Path, file: &std::path::Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let first = rel.components().next()?.as_os_str().to_string_lossy().into_owned();
    let name = first.trim_end_matches(".rs").to_string();
    (name != "lib").then_some(name)
}

/// The modules a line of code names through `crate::module`.
fn crate_paths(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(k) = rest.find("crate::") {
        let tail = &rest[k + "crate::".len()..];
        let end = tail.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(tail.len());
        out.push(tail[..end].to_string());
        // `use crate::{a::…, b::…}`: the names at the start of each group entry.
        if tail.starts_with('{') {
            let group = &tail[1..tail.find('}').unwrap_or(tail.len())];
            for item in group.split(',') {
                let item = item.trim();
                let end = item.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(item.len());
                out.push(item[..end].to_string());
            }
        }
        rest = &tail[end.max(1).min(tail.len())..];
    }
    out
}

#[test]
fn crate_paths_reads_plain_and_grouped_uses() {
    assert_eq!(crate_paths("use crate::gather::{LanePair, Neighbourhood};"), ["gather"]);
    assert_eq!(crate_paths("use crate::{lanes::Real, vector::Vector};"), ["", "lanes", "vector"]);
    assert_eq!(crate_paths("let x = crate::fill::avx2::f(crate::cpu::Simd::Auto);"), ["fill", "cpu"]);
}

/// The modules of sph-core form no import circle: every `crate::module` a file names (in a
/// `use` line or a path in code) is an edge from its top-level module, and the graph of
/// those edges is acyclic, so each layer builds on the ones below only (the lane types and
/// fills under the neighbour engine, the engine under the terms, all of them under the
/// solver). Submodules of one top-level module may use each other through `super`.
#[test]
fn sph_core_has_no_import_circle() {
    use std::collections::BTreeMap;
    let src = workspace_root().join("crates/sph-core/src");
    let files = files_with_ext(&src, ".rs");
    let modules: BTreeSet<String> = files.iter().filter_map(|f| core_module(&src, f)).collect();
    assert!(modules.contains("solver") && modules.contains("lanes"), "modules not found: {modules:?}");
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for f in &files {
        let Some(from) = core_module(&src, f) else { continue };
        let text = std::fs::read_to_string(f).unwrap_or_default();
        // The unit tests are not part of the layering (a kernel's tests may build a cloud).
        let text = text.split("#[cfg(test)]\nmod tests {").next().unwrap_or("");
        for (_, line) in code_lines(text) {
            for to in crate_paths(line) {
                if to != from && modules.contains(&to) {
                    edges.entry(from.clone()).or_default().insert(to);
                }
            }
        }
    }
    // Depth-first search; a back edge is a circle, reported as its path.
    fn visit(
        m: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(m) {
            Some(2) => return None,
            Some(1) => {
                let at = path.iter().position(|p| p == m).unwrap_or(0);
                let mut circle = path[at..].to_vec();
                circle.push(m.to_string());
                return Some(circle);
            }
            _ => {}
        }
        state.insert(m.to_string(), 1);
        path.push(m.to_string());
        for to in edges.get(m).into_iter().flatten() {
            if let Some(c) = visit(to, edges, state, path) {
                return Some(c);
            }
        }
        path.pop();
        state.insert(m.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in &modules {
        if let Some(circle) = visit(m, &edges, &mut state, &mut Vec::new()) {
            panic!("sph-core has an import circle: {}", circle.join(" → "));
        }
    }
}

/// One body per formula: a kernel or a pair term is written once, generic over the lane
/// type, so no function in the kernels' or the terms' files is a second copy of a formula
/// for one lane width (the `_simd` and `_lanes` forms that were kept in step by hand).
#[test]
fn every_formula_has_one_body() {
    let mut copies = Vec::new();
    for f in library_files() {
        let path = f.to_string_lossy().replace('\\', "/");
        let physics = path.contains("/kernel")
            || path.contains("/terms")
            || path.ends_with("repulsion.rs")
            || path.ends_with("tension.rs");
        if !physics {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        for (k, line) in code_lines(&text) {
            let Some(at) = line.find("fn ") else { continue };
            let name: String = line[at + 3..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
            if name.ends_with("_simd") || name.ends_with("_lanes") || name == "pair_both_simd" {
                copies.push(format!("{path}:{k}: fn {name}"));
            }
        }
    }
    assert!(copies.is_empty(), "a second body of a formula (write it once over `lanes::Real`): {copies:#?}");
}

/// The layering of ARCHITECTURE.md: sph-core knows nothing of walls, axisymmetry or MPI;
/// sph-walls depends on sph-core only; sph-axisym on sph-core and sph-walls; the runner `sph` on
/// all three; sph-mpi on the
/// libraries and the runner, with MPI behind its feature; no library crate does file
/// I/O (xtask is the only crate that writes files) or keeps a process-global switch (a
/// pass's choices are configuration, passed in).
#[test]
fn the_crates_keep_their_layers() {
    let root = workspace_root();
    let deps = |c: &str| -> BTreeSet<String> {
        let toml = std::fs::read_to_string(root.join("crates").join(c).join("Cargo.toml")).unwrap_or_default();
        let deps = toml.split("[dependencies]").nth(1).unwrap_or("").split("\n[").next().unwrap_or("").to_string();
        deps.lines()
            .filter_map(|l| l.split(['=', '.']).next())
            .map(|n| n.trim().to_string())
            .filter(|n| n.starts_with("sph-"))
            .collect()
    };
    assert!(deps("sph-core").is_empty(), "sph-core depends on {:?}", deps("sph-core"));
    assert_eq!(deps("sph-walls"), BTreeSet::from(["sph-core".to_string()]));
    assert_eq!(deps("sph-axisym"), BTreeSet::from(["sph-core".to_string(), "sph-walls".to_string()]));
    // The runner composes all three (an r–z scene file runs sph-axisym's solver).
    assert_eq!(
        deps("sph"),
        BTreeSet::from(["sph-core".to_string(), "sph-walls".to_string(), "sph-axisym".to_string()])
    );
    // The distributed run sits beside the runner, on the libraries; no crate needs MPI but
    // sph-mpi, and it only with its feature `mpi` (the workspace builds without MPI).
    assert_eq!(deps("sph-mpi"), BTreeSet::from(["sph-core".to_string(), "sph-walls".to_string()]));
    for c in ["sph-core", "sph-walls", "sph-axisym", "sph", "sph-mpi"] {
        let toml = std::fs::read_to_string(root.join("crates").join(c).join("Cargo.toml")).unwrap();
        let mpi: Vec<&str> =
            toml.lines().filter(|l| l.trim_start().starts_with("mpi ") && l.contains("version")).collect();
        let optional = mpi.iter().all(|l| l.contains("optional = true"));
        assert!(c == "sph-mpi" && optional || mpi.is_empty(), "{c} depends on MPI: {mpi:?}");
    }
    let mut bad = Vec::new();
    for f in library_files() {
        let path = f.display().to_string();
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        for (k, line) in code_lines(&text) {
            let core = path.contains("sph-core");
            if core && (line.contains("sph_walls") || line.contains("sph_axisym") || line.contains("mpi::")) {
                bad.push(format!("{path}:{k}: sph-core names a crate above it: {}", line.trim()));
            }
            for io in ["std::fs", "File::create", "OpenOptions"] {
                if line.contains(io) && !line.contains("include_str") {
                    bad.push(format!("{path}:{k}: file I/O in a library crate: {}", line.trim()));
                }
            }
            let t = line.trim_start();
            if (t.starts_with("static ") || t.starts_with("pub static ") || t.starts_with("pub(crate) static "))
                && (line.contains("Atomic") || line.contains("mut "))
            {
                bad.push(format!("{path}:{k}: a process-global switch: {}", line.trim()));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// The `figures/…` paths a page refers to (`](figures/x.svg)` or `src="figures/x.svg"`).
fn figure_refs(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for pat in ["](figures/", "src=\"figures/"] {
        let mut rest = text;
        while let Some(k) = rest.find(pat) {
            let tail = &rest[k + pat.len() - "figures/".len()..];
            let end = tail.find([')', '"', ' ']).unwrap_or(tail.len());
            out.push(tail[..end].to_string());
            rest = &tail[end..];
        }
    }
    out
}

#[test]
fn figure_refs_reads_markdown_images_and_html() {
    let t = "a ![x](figures/verify/a.svg) b <img src=\"figures/bench/b.svg\" alt=\"\"> c";
    assert_eq!(figure_refs(t), ["figures/verify/a.svg", "figures/bench/b.svg"]);
}

/// Every figure a page of the book shows exists under `docs/src/`, and every file under
/// `docs/src/figures/` is shown by some page (`cargo xtask figures` regenerates them).
#[test]
fn figures_and_pages_refer_to_each_other() {
    let src = workspace_root().join("docs/src");
    let mut referenced = BTreeSet::new();
    for page in files_with_ext(&src, ".md") {
        let text = std::fs::read_to_string(&page).unwrap_or_default();
        for r in figure_refs(&text) {
            assert!(src.join(&r).is_file(), "{} shows {r}, which does not exist", page.display());
            referenced.insert(r);
        }
    }
    for ext in [".svg", ".png", ".gif"] {
        for f in files_with_ext(&src.join("figures"), ext) {
            let rel = f.strip_prefix(&src).unwrap().to_string_lossy().replace('\\', "/");
            assert!(referenced.contains(&rel), "{rel} is shown by no page of docs/src");
        }
    }
}

/// The gallery page shows a picture of every scene `sph examples` ships (`cargo xtask figures
/// --only gallery` draws them), and names its file, so a new example scene cannot be shipped
/// without one.
#[test]
fn the_gallery_shows_every_shipped_scene() {
    let root = workspace_root();
    let page = std::fs::read_to_string(root.join("docs/src/gallery.md")).unwrap();
    let shown = figure_refs(&page);
    let scenes = files_with_ext(&root.join("crates/sph/scenes"), ".toml");
    assert!(scenes.len() >= 6, "{scenes:?}");
    for s in scenes {
        let name = s.file_stem().unwrap().to_string_lossy().into_owned();
        let picture = format!("figures/gallery/{name}.png");
        assert!(shown.contains(&picture), "docs/src/gallery.md does not show {picture}");
        assert!(page.contains(&format!("`{name}.toml`")), "docs/src/gallery.md does not name {name}.toml");
    }
}
