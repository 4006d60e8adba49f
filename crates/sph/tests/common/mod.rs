//! What the scene-file tests share: a scene loaded from text, and the error of one refused
//! (when loaded, or when built as `sph check` builds it) at its line.
#![allow(dead_code)]

use sph::run::{Mode, Outcome, RunOptions, run_scene};
use sph::{SceneError, load_str};
use std::path::Path;

/// The scene of `text` (read relative to the working folder).
pub fn scene(text: &str) -> sph::Scene {
    load_str(text, "scene.toml", Path::new("."), &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// Loads `text` and builds it (the errors found only when the particles and walls are made
/// come from the build), returning the error.
pub fn error_of(text: &str) -> SceneError {
    let built = load_str(text, "scene.toml", Path::new("."), &[]).and_then(|scene| {
        let options =
            RunOptions { out: std::env::temp_dir(), progress: false, interrupt: Default::default(), stop_after: None };
        run_scene(&scene, Mode::Check, options).map(|_| ())
    });
    match built {
        Ok(()) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

/// The (line, key and message) of a refused scene.
pub fn refused(text: &str) -> (usize, String) {
    match error_of(text) {
        SceneError::Invalid { line, key, message, .. } => (line, format!("{key}{message}")),
        other => panic!("not located: {other}"),
    }
}

/// The line (from 1) of the first line of `text` that holds `needle`.
pub fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).map(|k| k + 1).unwrap_or_else(|| panic!("no `{needle}`"))
}

/// Each `(from, to, key)` edit of `base` (every `from` replaced by `to`) is refused at the
/// first line that holds `key`.
pub fn each_refused_at_its_line(base: &str, cases: &[(&str, &str, &str)]) {
    for (from, to, key) in cases {
        let text = base.replace(from, to);
        assert_ne!(text, base, "{from}");
        let (line, message) = refused(&text);
        assert_eq!(line, line_of(&text, key), "{key}: {message}");
    }
}

/// Runs `scene` (`mode`) into `out`, stopping after `stop_after` steps if given.
pub fn run(scene: &sph::Scene, mode: Mode, out: &Path, stop_after: Option<u64>) -> Outcome {
    let options = RunOptions { out: out.to_path_buf(), progress: false, interrupt: Default::default(), stop_after };
    run_scene(scene, mode, options).unwrap_or_else(|e| panic!("{e}")).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs `scene` into `cut`, interrupted after `stop_after` steps, resumes it from its own
/// copy of the scene there, and asserts that its first `snapshots` snapshots and its series
/// are the bytes of the uninterrupted run already in `whole`.
pub fn cut_and_resumed_is_whole(scene: &sph::Scene, whole: &Path, cut: &Path, stop_after: u64, snapshots: usize) {
    let Outcome::Interrupted { .. } = run(scene, Mode::Run, cut, Some(stop_after)) else { panic!("not interrupted") };
    let text = std::fs::read_to_string(cut.join("scene.toml")).unwrap();
    let again = load_str(&text, "scene.toml", cut, &[]).unwrap();
    assert!(matches!(run(&again, Mode::Resume, cut, None), Outcome::Finished { .. }));
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    for k in 0..snapshots {
        let f = format!("particles_{k:05}.vtu");
        assert!(read(whole, &f) == read(cut, &f), "{f} differs after the resume");
    }
    assert_eq!(read(whole, "series.csv"), read(cut, "series.csv"));
}
