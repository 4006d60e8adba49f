//! `cargo xtask proptest`: every property test with a large case count.
//!
//! Property tests are the workspace tests whose name contains `prop_`. Each runs in its own
//! `cargo test --release` invocation with `PROPTEST_CASES` set, so the per-test counts and
//! times are reported; proptest prints the minimal failing input itself and persists it
//! under `proptest-regressions/` (committed), and `--seed` replays a run through
//! `PROPTEST_RNG_SEED`.

use std::process::Command;
use std::time::Instant;

/// Runs the property tests; returns whether all passed.
pub fn run(cases: u32, only: Option<&str>, seed: Option<u64>) -> Result<bool, String> {
    let root = crate::verify::workspace_root();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let list = Command::new(&cargo)
        .current_dir(&root)
        .args(["test", "--workspace", "--release", "--", "--list", "--format", "terse"])
        .output()
        .map_err(|e| format!("running cargo test --list: {e}"))?;
    if !list.status.success() {
        return Err(format!("cargo test --list failed:\n{}", String::from_utf8_lossy(&list.stderr)));
    }
    // `--list` prints, per test binary, lines `name: test`; cargo prints which binary on stderr.
    let stdout = String::from_utf8_lossy(&list.stdout);
    let mut names: Vec<String> = stdout
        .lines()
        .filter_map(|l| l.strip_suffix(": test"))
        .filter(|n| n.rsplit("::").next().is_some_and(|leaf| leaf.starts_with("prop_")))
        .filter(|n| only.is_none_or(|p| n.contains(p)))
        .map(String::from)
        .collect();
    names.sort();
    names.dedup();
    if names.is_empty() {
        return Err("no property test matched".into());
    }
    println!("{} property tests, {cases} cases each", names.len());
    let mut ok = true;
    for name in &names {
        let t0 = Instant::now();
        let mut cmd = Command::new(&cargo);
        cmd.current_dir(&root)
            .args(["test", "--workspace", "--release", "--quiet", "--", "--exact", name])
            .env("PROPTEST_CASES", cases.to_string());
        if let Some(s) = seed {
            cmd.env("PROPTEST_RNG_SEED", s.to_string());
        }
        let out = cmd.output().map_err(|e| format!("running {name}: {e}"))?;
        let secs = t0.elapsed().as_secs_f64();
        let text = String::from_utf8_lossy(&out.stdout);
        let ran = text.lines().filter(|l| l.contains(" passed;")).map(passed_count).sum::<usize>();
        if out.status.success() {
            println!("  ok   {name:60} {cases} cases  {secs:7.1} s  ({ran} test run)");
        } else {
            ok = false;
            println!("  FAIL {name:60} {secs:7.1} s");
            println!("{text}\n{}", String::from_utf8_lossy(&out.stderr));
            println!(
                "  replay: cargo xtask proptest --only {name} --cases {cases} (the minimal input is saved in proptest-regressions/)"
            );
        }
    }
    Ok(ok)
}

fn passed_count(line: &str) -> usize {
    line.split(';')
        .find_map(|part| part.trim().strip_prefix("test result: ok. ").or(Some(part.trim())))
        .and_then(|s| s.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(0)
}
