//! Every kind of bad scene gives an error naming the key, with its line and column in the
//! file (docs page `scene-files.md`, "Errors"), and nothing panics on a mutated file.

mod common;

use common::error_of;
use proptest::prelude::*;
use sph::{SceneError, load_str, run::Mode, run::RunOptions, run::run_scene};
use std::path::Path;

/// A small valid 2D dam break; each test breaks one thing in it.
const BASE: &str = r#"[scene]
name = "small"
dimension = "2d"
end_time = 0.05

[liquid]
rho0 = 1.0
c0 = 14.0
gravity = [0.0, -1.0]

[scheme]
dx = 0.1
viscosity = { alpha = 0.02 }

[[block]]
box = { min = [0.0, 0.0], max = [1.0, 1.0] }
hydrostatic = true

[[wall]]
name = "tank"
tank = { min = [0.0, 0.0], max = [2.0, 2.0] }
"#;

/// The (line, column, message) of an invalid scene.
fn located(text: &str) -> (usize, usize, String) {
    match error_of(text) {
        SceneError::Invalid { line, column, key, message, .. } => (line, column, format!("{key}{message}")),
        other => panic!("not located: {other}"),
    }
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).map(|k| k + 1).unwrap_or_else(|| panic!("no `{needle}`"))
}

#[test]
fn the_base_scene_is_valid() {
    let scene = load_str(BASE, "scene.toml", Path::new("."), &[]).unwrap();
    assert_eq!(scene.file.scene.name, "small");
}

#[test]
fn an_unknown_key_is_named_at_its_line() {
    let text = BASE.replace("viscosity = {", "viscosty = 1\nviscosity = {");
    let (line, column, message) = located(&text);
    assert_eq!((line, column), (line_of(&text, "viscosty"), 1), "{message}");
    assert!(message.contains("viscosty"), "{message}");
}

#[test]
fn a_missing_field_is_named() {
    let text = BASE.replace("c0 = 14.0\n", "");
    let (_, _, message) = located(&text);
    assert!(message.contains("c0"), "{message}");
}

#[test]
fn a_wrong_type_is_located() {
    let text = BASE.replace("dx = 0.1", "dx = \"fine\"");
    let (line, _, message) = located(&text);
    assert_eq!(line, line_of(&text, "dx = "), "{message}");
}

#[test]
fn a_negative_dx_is_located() {
    let text = BASE.replace("dx = 0.1", "dx = -0.1");
    let (line, column, message) = located(&text);
    assert_eq!((line, column), (line_of(&text, "dx = "), 6), "{message}");
    assert!(message.contains("scheme.dx"), "{message}");
}

#[test]
fn an_unknown_kernel_is_named() {
    let text = BASE.replace("dx = 0.1", "dx = 0.1\nkernel = \"wendland-c3\"");
    let (line, _, message) = located(&text);
    assert_eq!(line, line_of(&text, "kernel"), "{message}");
    assert!(message.contains("wendland-c3"), "{message}");
}

#[test]
fn a_negative_shifting_coefficient_is_located() {
    let text = BASE.replace("dx = 0.1", "dx = 0.1\nshifting = { a = -1.0 }");
    let (line, _, message) = located(&text);
    assert_eq!(line, line_of(&text, "shifting"), "{message}");
    assert!(message.contains("scheme.shifting.a"), "{message}");
}

#[test]
fn a_non_finite_number_is_located() {
    let text = BASE.replace("rho0 = 1.0", "rho0 = nan");
    let (line, _, message) = located(&text);
    assert_eq!(line, line_of(&text, "rho0"), "{message}");
    let text = BASE.replace("gravity = [0.0, -1.0]", "gravity = [0.0, -inf]");
    let (line, _, message) = located(&text);
    assert_eq!(line, line_of(&text, "gravity"), "{message}");
}

#[test]
fn overlapping_blocks_are_located_at_the_second() {
    let text = format!("{BASE}\n[[block]]\nbox = {{ min = [0.5, 0.5], max = [1.5, 1.5] }}\n");
    let (line, _, message) = located(&text);
    assert_eq!(
        line,
        text.lines().enumerate().filter(|(_, l)| l.contains("[[block]]")).map(|(k, _)| k + 1).last().unwrap(),
        "{message}"
    );
    assert!(message.contains("overlap"), "{message}");
}

#[test]
fn a_wall_cutting_a_block_is_located() {
    let text = BASE.replace("max = [2.0, 2.0]", "max = [0.5, 2.0]");
    let (line, _, message) = located(&text);
    assert!(line == line_of(&text, "tank = ") || line == line_of(&text, "[[wall]]"), "{line}: {message}");
}

#[test]
fn an_empty_block_is_located() {
    let text = BASE.replace("max = [1.0, 1.0]", "max = [0.01, 0.01]");
    let (line, _, message) = located(&text);
    assert_eq!(line, line_of(&text, "box = "), "{message}");
}

#[test]
fn a_periodic_box_shorter_than_the_support_is_located() {
    let text = format!("{BASE}\n[periodic]\nmin = [0.0, 0.0]\nmax = [0.2, 2.0]\naxes = [0]\n");
    let (line, _, message) = located(&text);
    assert!(line >= line_of(&text, "[periodic]"), "{line}: {message}");
}

#[test]
fn a_size_beyond_the_memory_is_refused_with_the_estimate() {
    let text = BASE.replace("dx = 0.1", "dx = 1e-7");
    let (line, _, message) = located(&text);
    assert_eq!(line, line_of(&text, "dx = "), "{message}");
    assert!(message.contains("GiB") || message.contains("memory"), "{message}");
}

#[test]
fn a_syntax_error_is_located() {
    let text = BASE.replace("end_time = 0.05", "end_time = = 0.05");
    let (line, _, message) = located(&text);
    assert_eq!(line, line_of(&text, "end_time"), "{message}");
}

#[test]
fn a_bad_override_is_named() {
    let e = load_str(BASE, "scene.toml", Path::new("."), &["scheme.dx".into()]).unwrap_err();
    assert!(matches!(e, SceneError::Override { .. }), "{e}");
    let e = load_str(BASE, "scene.toml", Path::new("."), &["scheme.dx=-1".into()]).unwrap_err();
    assert!(e.to_string().contains("scheme.dx"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    /// A mutated scene (a byte replaced, a line dropped, a number changed) loads, or fails
    /// with an error: it never panics.
    #[test]
    fn a_mutated_scene_never_panics(at in 0usize..BASE.len(), byte in prop::sample::select(b"0123456789-.=[]{}\"e ,\n".to_vec()),
                                   drop_line in 0usize..30, number in prop::sample::select(vec!["0", "-1", "1e300", "nan", "inf", "1e-300", "3"])) {
        let mut bytes = BASE.as_bytes().to_vec();
        bytes[at] = byte;
        let mutated = String::from_utf8_lossy(&bytes).to_string();
        let dropped: String = BASE.lines().enumerate().filter(|(k, _)| *k != drop_line).map(|(_, l)| format!("{l}\n")).collect();
        let renumbered = BASE.replacen("0.1", number, 1 + at % 2);
        for text in [mutated, dropped, renumbered] {
            if let Ok(scene) = load_str(&text, "scene.toml", Path::new("."), &[]) {
                let options = RunOptions { out: std::env::temp_dir(), progress: false, interrupt: Default::default(), stop_after: None };
                // A scene that loads must build or fail with an error; its check takes two steps.
                if scene.file.scheme.dx >= 0.05 {
                    let _ = run_scene(&scene, Mode::Check, options);
                }
            }
        }
    }
}

/// Regression: the wall-cuts-block check took a face's signed distance over its whole slab,
/// so the fluid in front of an obstacle was "behind" the obstacle's back face.
#[test]
fn an_obstacle_beside_the_fluid_does_not_cut_it() {
    let text = format!("{BASE}\n[[wall]]\nname = \"block\"\nobstacle = {{ min = [1.5, 0.0], max = [1.7, 0.3] }}\n");
    let scene = load_str(&text, "scene.toml", Path::new("."), &[]).unwrap();
    let options =
        RunOptions { out: std::env::temp_dir(), progress: false, interrupt: Default::default(), stop_after: None };
    let checked = run_scene(&scene, Mode::Check, options).unwrap();
    assert!(checked.is_ok(), "{checked:?}");
}
