//! `sph run` under an MPI launcher hands the run to `sph-mpi` (docs page `distributed.md`
//! §6), here without MPI: a stand-in script takes sph-mpi's place and writes down what it
//! was given. The real distributed run under `mpirun` is tested in sph-mpi's `ranks.rs`.
#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SPH: &str = env!("CARGO_BIN_EXE_sph");
const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam-break-2d.toml");

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sph-launcher").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A stand-in for sph-mpi that writes its arguments, one a line, and its
/// `RAYON_NUM_THREADS` to `said`, and prints a line.
fn stand_in(dir: &Path) -> (PathBuf, PathBuf) {
    let (script, said) = (dir.join("sph-mpi"), dir.join("said.txt"));
    let body = format!(
        "#!/bin/sh\nfor a in \"$@\"; do echo \"$a\"; done > {s}\necho \"threads=$RAYON_NUM_THREADS\" >> {s}\necho stand-in ran\n",
        s = said.display()
    );
    std::fs::write(&script, body).unwrap();
    Command::new("chmod").arg("+x").arg(&script).status().unwrap();
    (script, said)
}

/// `sph ARGS` with `variable=value` as if a launcher had started it, and sph-mpi at `binary`.
fn sph_launched(variable: &str, binary: &Path, args: &[&str]) -> Output {
    let mut command = Command::new(SPH);
    for v in ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"] {
        command.env_remove(v);
    }
    command.env_remove("RAYON_NUM_THREADS").env(variable, "2").env("SPH_MPI", binary).args(args).output().unwrap()
}

#[test]
fn sph_run_under_a_launcher_becomes_sph_mpi_run_with_the_scene_output_and_overrides() {
    let dir = scratch("run");
    let (script, said) = stand_in(&dir);
    let out = dir.join("out").display().to_string();
    for variable in ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"] {
        let args = ["run", SCENE, "--out", &out, "--set", "scheme.dx=0.05", "--threads", "3"];
        let run = sph_launched(variable, &script, &args);
        assert!(run.status.success(), "{variable}: {}", String::from_utf8_lossy(&run.stderr));
        assert_eq!(String::from_utf8_lossy(&run.stdout), "stand-in ran\n", "sph-mpi's output is the run's");
        let args: Vec<String> = std::fs::read_to_string(&said).unwrap().lines().map(String::from).collect();
        assert_eq!(args, ["run", SCENE, "--out", &out, "--set", "scheme.dx=0.05", "threads=3"], "{variable}");
        assert!(!Path::new(&out).exists(), "sph itself wrote nothing");
    }
}

#[test]
fn sph_run_under_a_launcher_defaults_to_the_output_folder_of_a_plain_run() {
    let dir = scratch("default-out");
    let (script, said) = stand_in(&dir);
    let run = sph_launched("OMPI_COMM_WORLD_SIZE", &script, &["run", SCENE]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let args = std::fs::read_to_string(&said).unwrap();
    assert_eq!(args, format!("run\n{SCENE}\n--out\nout/dam-break-2d\nthreads=\n"));
}

#[test]
fn a_bad_scene_under_a_launcher_is_refused_before_sph_mpi_starts() {
    let dir = scratch("bad-scene");
    let (script, said) = stand_in(&dir);
    let run = sph_launched("OMPI_COMM_WORLD_SIZE", &script, &["run", SCENE, "--set", "scheme.dx=-1"]);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("scheme.dx") && err.contains("-1"), "{err}");
    assert!(!said.exists(), "sph-mpi was not started");
}

#[test]
fn without_sph_mpi_a_launched_run_says_how_to_build_it() {
    let dir = scratch("missing");
    let absent = dir.join("no-such-sph-mpi");
    let run =
        sph_launched("OMPI_COMM_WORLD_SIZE", &absent, &["run", SCENE, "--out", &dir.join("out").display().to_string()]);
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("OMPI_COMM_WORLD_SIZE=2"), "{err}");
    assert!(err.contains("does not exist") && err.contains("cargo build --release -p sph-mpi --features mpi"), "{err}");
}

#[test]
fn resume_under_a_launcher_becomes_sph_mpi_resume_of_the_folder() {
    let dir = scratch("resume");
    let (script, said) = stand_in(&dir);
    let folder = dir.display().to_string();
    let run = sph_launched("PMI_SIZE", &script, &["resume", &folder, "--threads", "2"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert_eq!(std::fs::read_to_string(&said).unwrap(), format!("resume\n{folder}\nthreads=2\n"));
}

#[test]
fn check_with_ranks_adds_sph_mpi_s_partition_to_the_summary() {
    let dir = scratch("check");
    let (script, said) = stand_in(&dir);
    let mut command = Command::new(SPH);
    for v in ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"] {
        command.env_remove(v);
    }
    let check = command
        .env_remove("RAYON_NUM_THREADS")
        .env("SPH_MPI", &script)
        .args(["check", SCENE, "--ranks", "3"])
        .output()
        .unwrap();
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));
    let printed = String::from_utf8_lossy(&check.stdout);
    assert!(printed.starts_with("dam-break-2d: valid\n") && printed.ends_with("stand-in ran\n"), "{printed}");
    let args = std::fs::read_to_string(&said).unwrap();
    assert_eq!(args, format!("check\n{SCENE}\n--ranks\n3\nthreads=\n"));
    let zero = Command::new(SPH).args(["check", SCENE, "--ranks", "0"]).output().unwrap();
    assert!(String::from_utf8_lossy(&zero.stderr).contains("--ranks 0"), "{zero:?}");
}
