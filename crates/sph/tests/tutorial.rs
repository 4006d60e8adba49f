//! The tutorials' commands, run: every `sph …` line of a `sh` block of
//! `docs/src/tutorial.md` and `docs/src/tutorial-rz.md`, in order, from the workspace root, with the `sph` this build made,
//! its output folders moved under the test's temporary folder, and every `sph run` on a coarse
//! spacing and a short end time (so the page's commands are checked in seconds, not run at
//! their full size). Each must succeed, and the files the page lists must be there.

use std::path::{Path, PathBuf};
use std::process::Command;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// The `sph …` command lines of the page's ```sh blocks.
fn tutorial_commands(page: &str) -> Vec<Vec<String>> {
    let (mut inside, mut out) = (false, Vec::new());
    for line in page.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            inside = !inside && t == "```sh";
            continue;
        }
        if inside && let Some(rest) = t.strip_prefix("sph ") {
            out.push(rest.split_whitespace().map(str::to_string).collect());
        }
    }
    out
}

#[test]
fn the_tutorial_parser_reads_sh_blocks_only() {
    let page = "```text\nsph nothing\n```\n\n```sh\nsph check a.toml\n```\n```sh\nsph run a.toml --out out/x\n```\n";
    assert_eq!(tutorial_commands(page), [vec!["check", "a.toml"], vec!["run", "a.toml", "--out", "out/x"]]);
}

/// Runs every command of the page `page` (under `docs/src/`) with its output folders in the
/// test's temporary folder `tmp`.
fn run_page(page: &str, tmp: &Path, at_least: usize) {
    let root = workspace_root();
    let text = std::fs::read_to_string(root.join("docs/src").join(page)).unwrap();
    let commands = tutorial_commands(&text);
    assert!(commands.len() >= at_least, "{page} lost its commands: {commands:?}");
    let _ = std::fs::remove_dir_all(tmp);
    std::fs::create_dir_all(tmp).unwrap();
    for args in commands {
        // Output folders under the temporary folder.
        let mut args: Vec<String> = args
            .into_iter()
            .map(|a| match a.strip_prefix("out/") {
                Some(rest) => tmp.join(rest).to_string_lossy().into_owned(),
                None => a,
            })
            .collect();
        if args[0] == "run" {
            // Coarse and short, after the page's own overrides (the last `--set` of a key wins).
            for s in ["scheme.dx=0.1", "scene.end_time=0.3"] {
                args.extend(["--set".to_string(), s.to_string()]);
            }
        }
        if args[0] == "run" || args[0] == "resume" {
            args.push("--quiet".into());
        }
        let out = Command::new(env!("CARGO_BIN_EXE_sph")).args(&args).current_dir(&root).output().unwrap();
        assert!(
            out.status.success(),
            "{page}: sph {}: {}\n{}",
            args.join(" "),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn every_command_of_the_tutorial_runs() {
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("tutorial");
    run_page("tutorial.md", &tmp, 5);
    // The files §3 lists.
    let dir = tmp.join("dam-break-2d");
    for f in
        ["dam-break-2d.pvd", "particles_00000.vtu", "walls_00000.vtp", "series.csv", "checkpoint.bin", "scene.toml"]
    {
        assert!(dir.join(f).is_file(), "{f} missing from the tutorial's output folder");
    }
}

#[test]
fn every_command_of_the_rz_tutorial_runs() {
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("tutorial-rz");
    run_page("tutorial-rz.md", &tmp, 3);
    let dir = tmp.join("column-collapse-rz");
    let series = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    assert!(series.starts_with("t,r_front,height_on_axis,kinetic_energy\n"), "{series}");
    for f in ["column-collapse-rz.pvd", "particles_00000.vtu", "walls_00000.vtp", "checkpoint.bin"] {
        assert!(dir.join(f).is_file(), "{f} missing from the r–z tutorial's output folder");
    }
}
