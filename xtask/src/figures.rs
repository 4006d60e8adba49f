//! `cargo xtask figures`: the book's figures, regenerated from quick runs.
//!
//! Each section runs what draws its plots into `target/figures/SECTION/` and copies the SVGs
//! into `docs/src/figures/SECTION/`, with a footer naming the command, the commit and the
//! date (the caption on the page says where to read it). `verify`: one convergence plot per
//! study (the quick set); `bench`: the run-time-against-error fronts and the throughput
//! scaling of `cargo xtask bench --quick`; `stress`: the plots of `cargo xtask stress --quick`;
//! `gallery`: the pictures and animations of the shipped scenes (see `gallery`). The tidy test `figures_and_pages_refer_to_each_other`
//! fails when a page refers to a figure that does not exist or a figure no page uses.

use crate::verify::workspace_root;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The sections, in order: name, what it runs.
const SECTIONS: [&str; 4] = ["verify", "bench", "stress", "gallery"];

/// Runs the sections whose name contains `only` (all by default). Ok(false) when a run it
/// drew from failed its own checks (the figures are written all the same).
pub fn run(only: Option<&str>) -> Result<bool, String> {
    let root = workspace_root();
    let stamp = format!("cargo xtask figures · commit {} · {}", commit(&root), today());
    let mut ok = true;
    for section in SECTIONS.iter().filter(|s| only.is_none_or(|o| s.contains(o))) {
        let scratch = root.join("target/figures").join(section);
        let _ = std::fs::remove_dir_all(&scratch);
        std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
        ok &= match *section {
            "verify" => crate::verify::run(None, false, false, Some(scratch.clone()))?,
            "stress" => crate::stress::run(true, None, Some(scratch.clone()))?,
            "gallery" => crate::gallery::run(&scratch, &stamp).map(|()| true)?,
            // The fronts, then the throughput (its scaling plot; the second run draws no front).
            _ => {
                crate::bench::run(true, Some("pareto"), Some(scratch.clone()), None)?
                    & crate::bench::run(true, Some("throughput"), Some(scratch.clone()), None)?
            }
        };
        let dest = root.join("docs/src/figures").join(section);
        let n = publish(&scratch, &dest, &stamp)?;
        eprintln!("figures: {n} files into {}", dest.display());
    }
    Ok(ok)
}

/// Copies every `*.svg` of `from` into `to` (replacing what was there) with the footer, and
/// every `*.png` and `*.gif` as it is (the gallery draws the stamp into its pictures).
fn publish(from: &Path, to: &Path, stamp: &str) -> Result<usize, String> {
    let _ = std::fs::remove_dir_all(to);
    std::fs::create_dir_all(to).map_err(|e| format!("{}: {e}", to.display()))?;
    let mut names: Vec<PathBuf> = std::fs::read_dir(from)
        .map_err(|e| format!("{}: {e}", from.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "svg" || x == "png" || x == "gif"))
        .collect();
    names.sort();
    for p in &names {
        let out = to.join(p.file_name().ok_or("no file name")?);
        if p.extension().is_some_and(|x| x != "svg") {
            std::fs::copy(p, &out).map_err(|e| format!("{}: {e}", p.display()))?;
            continue;
        }
        let svg = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
        std::fs::write(&out, with_footer(&svg, stamp)).map_err(|e| format!("{}: {e}", out.display()))?;
    }
    Ok(names.len())
}

/// The SVG with a line of grey text in its bottom-left corner.
pub fn with_footer(svg: &str, stamp: &str) -> String {
    let height = svg
        .split_once("height=\"")
        .and_then(|(_, rest)| rest.split_once('"'))
        .and_then(|(h, _)| h.parse::<f64>().ok())
        .unwrap_or(480.0);
    let text = format!(
        "<text x=\"6\" y=\"{:.0}\" font-family=\"sans-serif\" font-size=\"10\" fill=\"#777\">{}</text>\n",
        height - 4.0,
        stamp.replace('&', "&amp;").replace('<', "&lt;")
    );
    match svg.rfind("</svg>") {
        Some(k) => format!("{}{}{}", &svg[..k], text, &svg[k..]),
        None => svg.to_string(),
    }
}

/// The short commit hash, `+dirty` when the tree has changes outside the figures.
fn commit(root: &Path) -> String {
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .current_dir(root)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let hash = git(&["rev-parse", "--short", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty = git(&["status", "--porcelain", "--", ".", ":!docs/src/figures"]).is_some_and(|s| !s.is_empty());
    if dirty { format!("{hash}+dirty") } else { hash }
}

/// Today's date (UTC), from the system clock.
fn today() -> String {
    let days =
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs() / 86_400).unwrap_or(0)
            as i64;
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_footer_goes_inside_the_svg_at_its_bottom() {
        let svg = "<svg width=\"720\" height=\"480\" xmlns=\"http://www.w3.org/2000/svg\">\n<rect/>\n</svg>\n";
        let out = with_footer(svg, "cargo xtask figures · commit abc · 2026-12-24");
        assert!(out.contains("y=\"476\""), "{out}");
        assert!(out.trim_end().ends_with("</svg>"));
        assert!(out.find("commit abc").unwrap() < out.rfind("</svg>").unwrap());
    }

    #[test]
    fn the_date_is_a_civil_date() {
        let d = today();
        assert_eq!(d.len(), 10);
        assert!(d.starts_with("20"), "{d}");
    }
}
