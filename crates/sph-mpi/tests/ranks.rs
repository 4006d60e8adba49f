//! Runs on 1, 2, 3 and 4 ranks under `mpirun` (feature `mpi`): the periodic Taylor–Green
//! vortex and the shipped 2D and 3D dam breaks give the one-rank run's bits after hundreds of steps
//! with a partition and migration every few; a rank that fails stops every rank with its
//! error, without a hang.
#![cfg(feature = "mpi")]

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_sph-mpi");

/// `mpirun -np ranks sph-mpi args…`, killed (and the test failed) after `limit`.
fn mpirun(ranks: usize, args: &[&str], limit: Duration) -> Output {
    mpirun_of(BIN, ranks, args, limit)
}

/// The `sph` command, which `cargo test --workspace` builds beside sph-mpi (as `.ci/run`
/// does before this test).
fn sph_command() -> String {
    let sph = std::path::Path::new(BIN).with_file_name(format!("sph{}", std::env::consts::EXE_SUFFIX));
    assert!(sph.exists(), "{} is missing: build it first (cargo test -p sph, or cargo build -p sph)", sph.display());
    sph.display().to_string()
}

/// `mpirun -np ranks BINARY args…`, killed (and the test failed) after `limit`.
fn mpirun_of(binary: &str, ranks: usize, args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new("mpirun")
        .args(["--oversubscribe", "-np", &ranks.to_string(), binary])
        .args(args)
        // Containers and CI machines run as root, which Open MPI refuses unless told.
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        // Two cores, up to four ranks: one rayon thread each.
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("mpirun (Open MPI's openmpi-bin) is on the PATH");
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            child.kill().ok();
            panic!("mpirun -np {ranks} {args:?} still running after {limit:?}: a hang");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("ranks");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn dam_break() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/../sph/scenes/dam-break-2d.toml").to_string()
}

/// The dump of a run on each rank count; all must be the one-rank run's bytes.
fn same_bits_on_1_to_4_ranks(name: &str, args: &[&str]) {
    same_bits_on(name, args, &[1, 2, 3, 4]);
}

/// The dump of a run on each of `ranks` (the first 1): all must be the one-rank run's
/// bytes, after 100 steps or more. Returns what the last run printed.
fn same_bits_on(name: &str, args: &[&str], ranks: &[usize]) -> String {
    let mut dumps = Vec::new();
    let mut said = String::new();
    for &r in ranks {
        let path = scratch(&format!("{name}-{r}.bin"));
        let path_s = path.display().to_string();
        let mut a: Vec<&str> = args.to_vec();
        a.extend(["--dump", &path_s]);
        let out = mpirun(r, &a, Duration::from_secs(300));
        assert!(out.status.success(), "{r} ranks: {}", String::from_utf8_lossy(&out.stderr));
        dumps.push(std::fs::read(&path).unwrap());
        said = String::from_utf8_lossy(&out.stdout).to_string();
    }
    let steps = u64::from_le_bytes(dumps[0][8..16].try_into().unwrap());
    assert!(steps >= 100, "{steps} steps");
    for (r, d) in ranks.iter().zip(&dumps).skip(1) {
        assert!(d == &dumps[0], "{name}: {r} ranks differ from one");
    }
    said
}

#[test]
fn the_periodic_taylor_green_vortex_has_the_one_rank_bits_on_2_3_and_4_ranks() {
    same_bits_on_1_to_4_ranks("taylor-green", &["taylor-green", "--side", "24", "--steps", "120"]);
}

#[test]
fn the_taylor_green_vortex_with_particle_shifting_has_the_one_rank_bits_on_2_3_and_4_ranks() {
    same_bits_on_1_to_4_ranks(
        "taylor-green-shifted",
        &["taylor-green", "--side", "24", "--shifting", "--steps", "100"],
    );
}

#[test]
fn the_shipped_dam_break_has_the_one_rank_bits_on_2_3_and_4_ranks() {
    let scene = dam_break();
    same_bits_on_1_to_4_ranks("dam-break", &["run", &scene, "--set", "scheme.dx=0.05", "--steps", "150"]);
}

#[test]
fn the_shipped_3d_dam_break_has_the_one_rank_bits_on_2_3_and_4_ranks() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../sph/scenes/dam-break-3d.toml");
    same_bits_on_1_to_4_ranks("dam-break-3d", &["run", scene, "--set", "scheme.dx=0.125", "--steps", "110"]);
}

/// Regression: a rank that owns no layer (seven ranks on the six layers of an 8 × 8
/// vortex; with the measured-cost balance it happened on four ranks when a rank was slowed)
/// stopped every rank with "invalid parameter `search radius` = 0". It now steps with the
/// others, holding nothing, and the run keeps the one-rank bits.
#[test]
fn a_rank_that_owns_no_layer_steps_with_the_others() {
    let args = ["taylor-green", "--side", "8", "--steps", "100", "--balance", "particles"];
    let said = same_bits_on("empty-rank", &args, &[1, 7]);
    assert!(said.contains(": 0 fluid, 0 halo"), "a rank holds nothing: {said}");
}

/// Another of the file's compositions, through the same dispatch as `sph run`: the cavity's
/// moving lid, laminar viscosity and Molteni and Colagrossi's δ-SPH, with the quintic spline.
#[test]
fn the_lid_driven_cavity_with_the_quintic_spline_has_the_one_rank_bits_on_2_3_and_4_ranks() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../sph/scenes/lid-driven-cavity-2d.toml");
    let args = ["run", scene, "--set", "scheme.dx=0.05", "--set", "scheme.kernel=\"quintic-spline\"", "--steps", "120"];
    same_bits_on_1_to_4_ranks("cavity-quintic", &args);
}

/// An r–z scene file through the same dispatch: rings, the ring kernel (four pairs at a
/// time, both gradients), ring-mass wall ghosts and the axis mirror, in slabs along z.
#[test]
fn the_shipped_rz_column_collapse_has_the_one_rank_bits_on_2_and_3_ranks() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../sph/scenes/column-collapse-rz.toml");
    same_bits_on("column-collapse-rz", &["run", scene, "--set", "scheme.dx=0.1", "--steps", "150"], &[1, 2, 3]);
}

#[test]
fn bad_input_on_one_rank_stops_every_rank_with_its_error() {
    let scene = dam_break();
    let out = mpirun(3, &["run", &scene, "--steps", "5", "--test-bad-input-rank", "1"], Duration::from_secs(60));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("rank 1:") && err.contains("dam-break-2d.missing"), "{err}");
}

#[test]
fn divergence_on_one_rank_stops_every_rank_with_its_error() {
    let args = ["taylor-green", "--side", "24", "--steps", "20", "--test-diverge-rank", "2"];
    let out = mpirun(3, &args, Duration::from_secs(60));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("rank 2:") && err.contains("diverged"), "{err}");
}

/// `args` for `steps` on one rank, against `first` steps on `a` ranks, a checkpoint, and
/// the rest on `b` ranks from it: the same bits.
fn restart_on_another_rank_count(name: &str, args: &[&str], (steps, first): (u64, u64), (a, b): (usize, usize)) {
    let path = |what: &str| scratch(&format!("{name}-{what}")).display().to_string();
    let (whole, cp, resumed) = (path("whole.bin"), path("checkpoint"), path("resumed.bin"));
    let run = |ranks: usize, extra: &[&str]| {
        let mut all: Vec<&str> = args.to_vec();
        all.extend(extra);
        let out = mpirun(ranks, &all, Duration::from_secs(300));
        assert!(out.status.success(), "{ranks} ranks {extra:?}: {}", String::from_utf8_lossy(&out.stderr));
    };
    let (steps, first, rest) = (steps.to_string(), first.to_string(), (steps - first).to_string());
    run(1, &["--steps", &steps, "--dump", &whole]);
    run(a, &["--steps", &first, "--checkpoint", &cp]);
    run(b, &["--steps", &rest, "--restart", &cp, "--dump", &resumed]);
    assert!(std::fs::read(&whole).unwrap() == std::fs::read(&resumed).unwrap(), "{name}: the resumed run differs");
}

#[test]
fn a_checkpoint_written_on_three_ranks_continues_on_two_with_the_same_bits() {
    // 37 is between two re-sorts (every 5 steps): the restart's ranks are not slabs yet.
    restart_on_another_rank_count("taylor-green", &["taylor-green", "--side", "24"], (90, 37), (3, 2));
}

#[test]
fn a_dam_break_checkpoint_written_on_four_ranks_continues_on_three_with_the_same_bits() {
    let scene = dam_break();
    let args = ["run", &scene, "--set", "scheme.dx=0.05"];
    restart_on_another_rank_count("dam-break", &args, (160, 83), (4, 3));
}

#[test]
fn check_reports_the_partition_of_a_scene_without_mpirun() {
    let out = Command::new(BIN).args(["check", &dam_break(), "--ranks", "3"]).output().unwrap();
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(said.contains("3200 fluid particles on 3 ranks"), "{said}");
    let fluid: usize = said
        .lines()
        .filter(|l| l.trim_start().starts_with("rank "))
        .map(|l| l.split(", ").nth(1).unwrap().split(' ').next().unwrap().parse::<usize>().unwrap())
        .sum();
    assert_eq!(fluid, 3200, "{said}");
    // `sph check --ranks` shows the same partition after its own summary.
    let through_sph = Command::new(sph_command()).args(["check", &dam_break(), "--ranks", "3"]).output().unwrap();
    let printed = String::from_utf8_lossy(&through_sph.stdout);
    assert!(through_sph.status.success(), "{}", String::from_utf8_lossy(&through_sph.stderr));
    assert!(printed.starts_with("dam-break-2d: valid\n") && printed.ends_with(&*said), "{printed}");
}

/// A run folder interrupted on three ranks (by `--steps`, between its two checkpoints) and
/// resumed from it on two gives the uninterrupted one-rank run: its series, its snapshots'
/// collection and its final bits.
#[test]
fn a_run_folder_interrupted_on_three_ranks_resumes_on_two_with_the_same_bits() {
    let scene = dam_break();
    let sets = ["--set", "scheme.dx=0.05", "--set", "scene.end_time=0.3", "--set", "output.checkpoint_every=2"];
    let folder = |name: &str| {
        let dir = scratch(name);
        std::fs::remove_dir_all(&dir).ok();
        (dir.display().to_string(), scratch(&format!("{name}.bin")).display().to_string())
    };
    let ok = |out: Output| assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let limit = Duration::from_secs(300);
    let (whole, whole_dump) = folder("whole-run");
    let mut args: Vec<&str> = vec!["run", &scene, "--out", &whole, "--dump", &whole_dump];
    args.extend(sets);
    ok(mpirun(1, &args, limit));
    let dump = std::fs::read(&whole_dump).unwrap();
    let steps = u64::from_le_bytes(dump[8..16].try_into().unwrap());
    // Stopped half way: after the checkpoint at t = 0.1 (snapshots 0 and 1), before t = 0.2.
    let (cut, cut_dump) = folder("cut-run");
    let half = (steps / 2).to_string();
    let mut args: Vec<&str> = vec!["run", &scene, "--out", &cut, "--steps", &half];
    args.extend(sets);
    ok(mpirun(3, &args, limit));
    let read = |dir: &str, file: &str| std::fs::read_to_string(PathBuf::from(dir).join(file)).unwrap();
    assert_eq!(read(&cut, "series.csv").lines().count(), 3, "the header and t = 0, 0.1");
    ok(mpirun(2, &["resume", &cut, "--dump", &cut_dump], limit));
    assert!(std::fs::read(&cut_dump).unwrap() == dump, "the resumed run's bits differ");
    assert_eq!(read(&cut, "series.csv"), read(&whole, "series.csv"));
    assert_eq!(read(&cut, "dam-break-2d.pvd").matches(".pvtu").count(), 4);
    assert!(read(&cut, "sph.log").contains("resumed at t = 0.1"), "{}", read(&cut, "sph.log"));
    // A folder without a run is refused on every rank, naming what is missing.
    let empty = mpirun(2, &["resume", &scratch("no-run").display().to_string()], limit);
    assert!(!empty.status.success());
    assert!(String::from_utf8_lossy(&empty.stderr).contains("scene.toml"), "{empty:?}");
}

/// The output of a dam break on one rank (`sph-mpi run`) and on three through the `sph`
/// command (`mpirun -np 3 sph run`, which hands the run to sph-mpi): the series byte for
/// byte, and the three ranks' parallel VTK assembled by VTK's own reader (`SPH_VTK_PYTHON`
/// names a Python with the `vtk` package, which `.ci/run` installs; the test fails when
/// `SPH_REQUIRE_VTK=1` and there is none, so CI cannot skip it unseen).
#[test]
fn three_ranks_of_sph_run_write_the_one_rank_series_and_parallel_vtk_that_vtk_reads() {
    let scene = dam_break();
    let sph = sph_command();
    let run = |ranks: usize| {
        let dir = scratch(&format!("out-{ranks}"));
        std::fs::remove_dir_all(&dir).ok();
        let out = dir.display().to_string();
        let args = ["run", &scene, "--set", "scheme.dx=0.05", "--set", "scene.end_time=0.3", "--out", &out];
        let binary = if ranks == 1 { BIN } else { &sph };
        let run = mpirun_of(binary, ranks, &args, Duration::from_secs(300));
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        dir
    };
    let (one, three) = (run(1), run(3));
    let series = |dir: &std::path::Path| std::fs::read_to_string(dir.join("series.csv")).unwrap();
    assert!(series(&one).starts_with("t,x_front,column_height,kinetic_energy\n"), "{}", series(&one));
    assert_eq!(series(&one).lines().count(), 5, "{}", series(&one));
    assert_eq!(series(&three), series(&one));
    // Every output time: a .pvtu and a piece from each rank, the first at t = 0.
    let names: Vec<String> =
        std::fs::read_dir(&three).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    assert_eq!(names.iter().filter(|n| n.ends_with(".pvtu")).count(), 4, "{names:?}");
    assert_eq!(names.iter().filter(|n| n.ends_with(".vtu")).count(), 12, "{names:?}");
    let Ok(python) = std::env::var("SPH_VTK_PYTHON") else {
        assert!(std::env::var("SPH_REQUIRE_VTK").is_err(), "SPH_REQUIRE_VTK is set but SPH_VTK_PYTHON is not");
        eprintln!("VTK read-back skipped: set SPH_VTK_PYTHON to a Python with the vtk package");
        return;
    };
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/pvtu_read_back.py");
    let out = three.display().to_string();
    let read = Command::new(python).args([script, &out, "3"]).output().unwrap();
    let said = String::from_utf8_lossy(&read.stdout).to_string() + &String::from_utf8_lossy(&read.stderr);
    assert!(read.status.success(), "VTK's readers failed:\n{said}");
    // The pieces' own densities, read by sph's reader, sum to what VTK assembled.
    let ours: f64 = (0..3)
        .map(|r| {
            let (_, arrays) = sph::vtk::read_particles(&three.join(format!("particles_00003_r{r}.vtu"))).unwrap();
            arrays.iter().find(|a| a.0 == "density").map(|a| a.2.iter().sum::<f64>()).unwrap()
        })
        .sum();
    let theirs: f64 = said.split_whitespace().last().unwrap().parse().unwrap();
    assert!(said.starts_with("points 800 "), "{said}");
    assert!((ours - theirs).abs() <= 1e-9 * ours, "{ours} against {theirs}");
}

/// A solid scene is not distributed yet: every rank refuses it by name, at once, without a
/// hang (its state does not travel between ranks).
#[test]
fn a_solid_scene_is_refused_by_name_on_every_rank() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../sph/scenes/taylor-bar-rz.toml");
    let out = scratch("solid").display().to_string();
    let run = mpirun(2, &["run", scene, "--out", &out], Duration::from_secs(120));
    assert!(!run.status.success());
    let said = String::from_utf8_lossy(&run.stderr);
    assert!(said.contains("solid scenes") && said.contains("sph run"), "{said}");
}

#[test]
fn a_gas_scene_is_refused_by_name_on_every_rank() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../sph/scenes/sedov-blast-2d.toml");
    let out = scratch("gas").display().to_string();
    let run = mpirun(2, &["run", scene, "--out", &out], Duration::from_secs(120));
    assert!(!run.status.success());
    let said = String::from_utf8_lossy(&run.stderr);
    assert!(said.contains("gas scenes") && said.contains("sph run"), "{said}");
}
