//! Cross-crate integration tests and the tidy checks of the sph workspace live in `tests/`;
//! this library only holds helpers they share.

use std::path::{Path, PathBuf};

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_default()
}

/// Every file under `dir` (recursively) whose name ends with `ext`, skipping `target`.
pub fn files_with_ext(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else { continue };
        for e in rd.flatten() {
            let p = e.path();
            let name = e.file_name();
            if p.is_dir() {
                if name != "target" && name != ".git" && name != "book" {
                    stack.push(p);
                }
            } else if p.to_string_lossy().ends_with(ext) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The docs' usage page: its Rust examples are compiled and run as doc tests, so the page
/// cannot drift from the API.
#[doc = include_str!("../docs/src/usage.md")]
#[cfg(doctest)]
pub struct UsagePageDoctests;

/// The docs' page on writing a pair term: its example is compiled and run as a doc test.
#[doc = include_str!("../docs/src/adding-a-term.md")]
#[cfg(doctest)]
pub struct AddingATermDoctests;

/// The docs' page on writing a material model: its example is compiled and run as a doc test.
#[doc = include_str!("../docs/src/adding-a-material.md")]
#[cfg(doctest)]
pub struct AddingAMaterialDoctests;
