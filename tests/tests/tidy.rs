//! Tidy checks that keep the tree honest: module docs on every Rust file, no ignored tests,
//! every seed equation cited in the code derived somewhere in the docs, every study id the
//! docs name registered in `cargo xtask verify`, and no control characters in the text.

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
    for prefix in ["core/", "walls/", "axisym/"] {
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
    let solver = std::fs::read_to_string(workspace_root().join("crates/sph-core/src/solver.rs")).unwrap();
    let guard = "if const { K::ANTISYMMETRIC && T::TWO_SIDED }\n        && let Some(scratch) = once\n    {";
    let call = "pairs_once(nb,";
    let (at_guard, at_call) = (solver.find(guard), solver.find(call));
    assert!(
        matches!((at_guard, at_call), (Some(g), Some(c)) if g < c && !solver[g..c].contains("\n    }\n")),
        "solver.rs: the call `{call}` must sit inside `{guard}` (found the guard at {at_guard:?}, the call at {at_call:?})"
    );
    assert_eq!(solver.matches(call).count(), 1, "solver.rs: one call of the once-pass");
}
