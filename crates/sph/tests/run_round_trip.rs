//! A scene run end to end: its VTK files read back (by our reader, and by VTK's own XML
//! readers when a Python with the `vtk` package is given), a resumed run equal bitwise to an
//! uninterrupted one, every example scene running a few steps (docs page `scene-files.md`).

use sph::run::{Mode, Outcome, RunOptions, run_scene};
use sph::{Scene, examples, load_str, vtk};
use std::path::{Path, PathBuf};

/// A fresh, empty output folder for one test.
fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sph-tests").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The 2D dam break example at a coarse spacing, to `end` with snapshots every 0.05.
fn coarse_dam_break(end: f64) -> Scene {
    let text = examples::get("dam-break-2d").unwrap();
    let sets = ["scheme.dx=0.05".to_string(), format!("scene.end_time={end}"), "output.interval=0.05".to_string()];
    load_str(text, "dam-break-2d.toml", Path::new("."), &sets).unwrap()
}

fn run(scene: &Scene, mode: Mode, out: &Path, stop_after: Option<u64>) -> Outcome {
    let options = RunOptions { out: out.to_path_buf(), progress: false, interrupt: Default::default(), stop_after };
    run_scene(scene, mode, options).unwrap().unwrap()
}

/// The array `name` of a snapshot read back.
fn array<'a>(arrays: &'a vtk::Arrays, name: &str) -> &'a [f64] {
    &arrays.iter().find(|(n, _, _)| n == name).unwrap_or_else(|| panic!("no array {name}")).2
}

#[test]
fn a_run_writes_vtk_that_reads_back_with_every_field() {
    let out = out_dir("round-trip");
    let scene = coarse_dam_break(0.1);
    let Outcome::Finished { frames, .. } = run(&scene, Mode::Run, &out, None) else { panic!("not finished") };
    assert_eq!(frames, 3);
    let (n, arrays) = vtk::read_particles(&out.join("particles_00002.vtu")).unwrap();
    assert_eq!(n, 800, "a 1 × 2 column at dx = 0.05");
    for name in ["id", "block", "velocity", "speed", "density", "pressure", "mass", "smoothing_length"] {
        let a = array(&arrays, name);
        assert!(a.iter().all(|v| v.is_finite()), "{name}");
    }
    let mut ids = array(&arrays, "id").to_vec();
    ids.sort_by(f64::total_cmp);
    assert!(ids.iter().enumerate().all(|(k, &i)| i == k as f64), "every particle once");
    // The column has started to fall: the points moved, the speeds are those of the velocity.
    let v = array(&arrays, "velocity");
    let speed = array(&arrays, "speed");
    for k in 0..n {
        let norm = (v[3 * k].powi(2) + v[3 * k + 1].powi(2)).sqrt();
        assert!((norm - speed[k]).abs() <= 1e-12 * (1.0 + norm));
        assert_eq!(v[3 * k + 2], 0.0, "2D: no z velocity");
    }
    assert!(speed.iter().any(|&s| s > 1e-3));
    let pvd = std::fs::read_to_string(out.join("dam-break-2d.pvd")).unwrap();
    assert_eq!(pvd.matches("particles_").count(), 3);
    assert_eq!(pvd.matches("walls_").count(), 3);
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    assert_eq!(series.lines().count(), 4, "a header and a row a snapshot:\n{series}");
    vtk_reads(&out);
}

/// VTK's own XML readers open the run's files, and agree with ours. Runs when
/// `SPH_VTK_PYTHON` names a Python with the `vtk` package (`.ci/run` installs one); fails when
/// `SPH_REQUIRE_VTK=1` and there is none, so CI cannot skip it unseen.
fn vtk_reads(out: &Path) {
    let Ok(python) = std::env::var("SPH_VTK_PYTHON") else {
        assert!(std::env::var("SPH_REQUIRE_VTK").is_err(), "SPH_REQUIRE_VTK is set but SPH_VTK_PYTHON is not");
        eprintln!("VTK read-back skipped: set SPH_VTK_PYTHON to a Python with the vtk package");
        return;
    };
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/vtk_read_back.py");
    let run = std::process::Command::new(python).arg(script).arg(out).output().unwrap();
    let said = String::from_utf8_lossy(&run.stdout).to_string() + &String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "VTK's readers failed:\n{said}");
    // The script prints `id density_sum` of the last snapshot: the same as ours.
    let (_, arrays) = vtk::read_particles(&out.join("particles_00002.vtu")).unwrap();
    let ours: f64 = array(&arrays, "density").iter().sum();
    let theirs: f64 = said
        .lines()
        .find_map(|l| l.strip_prefix("density_sum "))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no density_sum in:\n{said}"));
    assert!((ours - theirs).abs() <= 1e-12 * ours.abs(), "ours {ours}, VTK's {theirs}");
}

#[test]
fn a_resumed_run_is_bitwise_the_uninterrupted_one() {
    let scene = coarse_dam_break(0.15);
    let whole = out_dir("resume-whole");
    run(&scene, Mode::Run, &whole, None);
    let cut = out_dir("resume-cut");
    // Stop mid-interval (the first interval takes about 50 steps).
    let Outcome::Interrupted { time } = run(&scene, Mode::Run, &cut, Some(70)) else { panic!("not interrupted") };
    assert!(time > 0.05 && time < 0.1, "{time}");
    // Resume reads the scene from the output folder, as `sph resume DIR` does.
    let text = std::fs::read_to_string(cut.join("scene.toml")).unwrap();
    let again = load_str(&text, "scene.toml", &cut, &[]).unwrap();
    assert!(matches!(run(&again, Mode::Resume, &cut, None), Outcome::Finished { .. }));
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(read(&whole, "series.csv"), read(&cut, "series.csv"));
    for k in 0..4 {
        let f = format!("particles_{k:05}.vtu");
        assert!(read(&whole, &f) == read(&cut, &f), "{f} differs");
    }
    assert_eq!(read(&whole, "dam-break-2d.pvd"), read(&cut, "dam-break-2d.pvd"));
}

/// A resume after the folder's `output.interval` was made 100 times smaller wrote a
/// snapshot for every output time it had "missed", all at the checkpoint's time; now it is
/// refused with the field named, and a longer end time alone still resumes.
#[test]
fn resume_refuses_a_changed_output_interval() {
    let scene = coarse_dam_break(0.15);
    let cut = out_dir("resume-interval");
    let Outcome::Interrupted { .. } = run(&scene, Mode::Run, &cut, Some(70)) else { panic!("not interrupted") };
    let text = std::fs::read_to_string(cut.join("scene.toml")).unwrap();
    let edited = load_str(&text, "scene.toml", &cut, &["output.interval=0.0005".into()]).unwrap();
    let options = RunOptions { out: cut.clone(), progress: false, interrupt: Default::default(), stop_after: None };
    let said = run_scene(&edited, Mode::Resume, options).unwrap().unwrap_err().to_string();
    assert!(said.contains("`output.interval` = 0.0005") && said.contains("restore"), "{said}");
    let files = std::fs::read_dir(&cut).unwrap().count();
    assert!(files < 20, "the refused resume wrote files: {files}");
    let longer = load_str(&text, "scene.toml", &cut, &["scene.end_time=0.2".into()]).unwrap();
    assert!(matches!(run(&longer, Mode::Resume, &cut, None), Outcome::Finished { .. }));
}

#[test]
fn every_example_scene_runs_a_few_steps() {
    for (name, text) in examples::ALL {
        let scene = load_str(text, name, Path::new("."), &[]).unwrap_or_else(|e| panic!("{e}"));
        let out = out_dir(&format!("example-{name}"));
        match run(&scene, Mode::Run, &out, Some(3)) {
            Outcome::Interrupted { time } => assert!(time > 0.0, "{name}"),
            other => panic!("{name}: {other:?}"),
        }
        let (n, arrays) = vtk::read_particles(&out.join("particles_interrupted.vtu")).unwrap();
        assert!(n > 0 && array(&arrays, "density").iter().all(|r| r.is_finite() && *r > 0.0), "{name}");
    }
}

#[test]
fn the_example_dam_break_is_the_built_in_one() {
    // `cargo xtask run dam-break-2d` and the example file build the same particles.
    let scene = load_str(examples::get("dam-break-2d").unwrap(), "dam-break-2d.toml", Path::new("."), &[]).unwrap();
    let options = RunOptions { out: PathBuf::new(), progress: false, interrupt: Default::default(), stop_after: None };
    let Ok(Outcome::Checked(s)) = run_scene(&scene, Mode::Check, options).unwrap() else { panic!("no summary") };
    assert_eq!(s.blocks, vec![3200]);
    assert!((s.h - 1.3 * 0.025).abs() < 1e-15);
}

#[test]
fn a_scene_with_particle_shifting_shifts_and_resumes_bitwise() {
    // The dam break with shifting and its free-surface treatment: the particles end
    // elsewhere than without it (the shift is applied), and an interrupted run resumes to
    // the uninterrupted one's bits (the shift's state is the particles').
    let with = |extra: &[&str]| {
        let text = examples::get("dam-break-2d").unwrap();
        let mut sets =
            vec!["scheme.dx=0.1".to_string(), "scene.end_time=0.2".to_string(), "output.interval=0.1".to_string()];
        sets.extend(extra.iter().map(|s| s.to_string()));
        load_str(text, "dam-break-2d.toml", Path::new("."), &sets).unwrap()
    };
    let shifted = with(&["scheme.shifting={ a = 2.0 }"]);
    let last = |out: &Path| vtk::read_particles(&out.join("particles_00002.vtu")).unwrap();
    let (a, b, c) = (out_dir("shift-on"), out_dir("shift-off"), out_dir("shift-cut"));
    assert!(matches!(run(&shifted, Mode::Run, &a, None), Outcome::Finished { .. }));
    assert!(matches!(run(&with(&[]), Mode::Run, &b, None), Outcome::Finished { .. }));
    let (on, off) = (last(&a), last(&b));
    assert_ne!(array(&on.1, "Points"), array(&off.1, "Points"), "shifting moved nothing");
    assert!(matches!(run(&shifted, Mode::Run, &c, Some(7)), Outcome::Interrupted { .. }));
    assert!(matches!(run(&shifted, Mode::Resume, &c, None), Outcome::Finished { .. }));
    assert_eq!(array(&last(&c).1, "Points"), array(&on.1, "Points"));
}

#[test]
fn a_scene_that_chooses_its_fields_writes_only_those() {
    let text = examples::get("dam-break-2d").unwrap();
    let sets = [
        "scheme.dx=0.1".to_string(),
        "scene.end_time=0.05".to_string(),
        "output.fields=[\"pressure\", \"speed\"]".to_string(),
    ];
    let scene = load_str(text, "dam-break-2d.toml", Path::new("."), &sets).unwrap();
    let out = out_dir("fields");
    assert!(matches!(run(&scene, Mode::Run, &out, None), Outcome::Finished { .. }));
    let (n, arrays) = vtk::read_particles(&out.join("particles_00000.vtu")).unwrap();
    let names: Vec<&str> = arrays.iter().map(|a| a.0.as_str()).collect();
    assert!(n > 0 && names.contains(&"pressure") && names.contains(&"speed"), "{names:?}");
    for absent in ["id", "block", "velocity", "density", "mass", "smoothing_length", "rank"] {
        assert!(!names.contains(&absent), "{absent} written: {names:?}");
    }
    // The state as built already has its pressures (regression of the zero first snapshot).
    assert!(array(&arrays, "pressure").iter().any(|&p| p > 0.1), "no hydrostatic pressure in the first snapshot");
}
