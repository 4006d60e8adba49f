//! The `wall-force` probe (docs page `scene-files.md` §2.7) against the forces of still water,
//! which hydrostatics gives exactly: on a floor the weight of the water above it, on a side
//! wall ½ ρ g H² per unit depth (2D) with its torque ρ g H³/6 about the wall's foot, on the
//! floor of a round tank in r–z ρ g H π R², on a 3D tank's floor ρ g H A. The series' first
//! row is the state as built (hydrostatic density); after it, the water column rings in its
//! quarter-wave acoustic mode (period 4H/c0, a few per cent of the load in 2D and 3D, which
//! the loads follow, as the floor must also stop the column's breathing), so the later
//! loads are compared as their mean over two whole periods, sixteen rows. The Cartesian
//! tanks run at h/dx = 1.5, where the Wendland C2 kernel's first moment on the lattice is
//! 0.997; at the default 1.3 it is 0.974, the pressure gradient reads 2.6 % low, and still
//! water settles 2.7 % above ρ g d, which its loads follow (docs page `scene-files.md` §2.7).

use sph::{SceneError, load_str, run::Mode, run::Outcome, run::RunOptions, run::run_scene};
use std::path::{Path, PathBuf};

/// Runs `text` to its end and returns the series' header, its first row and the mean of
/// every row but the last.
fn series(text: &str, name: &str) -> (Vec<String>, Vec<f64>, Vec<f64>) {
    let scene = load_str(text, "scene.toml", Path::new("."), &[]).unwrap_or_else(|e| panic!("{e}"));
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("wall-force-{name}"));
    let _ = std::fs::remove_dir_all(&out);
    let options = RunOptions { out: out.clone(), progress: false, interrupt: Default::default(), stop_after: None };
    let outcome = run_scene(&scene, Mode::Run, options).unwrap().unwrap();
    assert!(matches!(outcome, Outcome::Finished { .. }), "{outcome:?}");
    let text = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let n = rows.len() - 1;
    let mean = (0..rows[0].len()).map(|c| rows[..n].iter().map(|r| r[c]).sum::<f64>() / n as f64).collect();
    (header, rows[0].clone(), mean)
}

fn column(header: &[String], row: &[f64], name: &str) -> f64 {
    row[header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no {name} in {header:?}"))]
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!((got - want).abs() <= tol * want.abs(), "{what}: {got} against {want} (tolerance {tol})");
}

const TANK_2D: &str = r#"[scene]
name = "still-2d"
dimension = "2d"
end_time = 0.4

[liquid]
rho0 = 1.0
c0 = 20.0
gravity = [0.0, -1.0]

[scheme]
dx = 0.05
h_over_dx = 1.5
viscosity = { alpha = 0.02 }
density_diffusion = { model = "fourtakas" }

[[block]]
box = { min = [0.0, 0.0], max = [2.0, 1.0] }
hydrostatic = true

[[wall]]
name = "floor"
segment = { a = [0.0, 0.0], b = [2.0, 0.0], normal = [0.0, 1.0] }

[[wall]]
name = "left"
segment = { a = [0.0, 0.0], b = [0.0, 1.5], normal = [1.0, 0.0] }

[[wall]]
name = "right"
segment = { a = [2.0, 0.0], b = [2.0, 1.5], normal = [-1.0, 0.0] }

[output]
interval = 0.025

[[output.probe]]
kind = "pressure"
name = "p_mid"
at = [1.0, 0.5]

[[output.probe]]
kind = "wall-force"
name = "floor"
wall = "floor"

[[output.probe]]
kind = "wall-force"
name = "left"
wall = "left"

[[output.probe]]
kind = "wall-force"
name = "right"
wall = "right"
about = [2.0, 0.0]
"#;

#[test]
fn still_water_loads_the_floor_and_the_side_walls_of_a_2d_tank() {
    let (h, first, mean) = series(TANK_2D, "2d");
    assert_eq!(h, ["t", "p_mid", "floor_fx", "floor_fy", "left_fx", "left_fy", "right_fx", "right_fy", "right_torque"]);
    // The state as built holds the hydrostatic pressure exactly, which the wall fit
    // reproduces; the mean of the run holds the scheme's pressures.
    for (row, tol) in [(&first, 0.005), (&mean, 0.01)] {
        // ρ g H L = 2 down on the floor; ½ ρ g H² = 0.5 outward on each side; the right
        // wall's torque about its foot −ρ g H³/6 (the load pushes it clockwise).
        close("floor", column(&h, row, "floor_fy"), -2.0, tol);
        close("left", column(&h, row, "left_fx"), -0.5, 2.0 * tol);
        close("right", column(&h, row, "right_fx"), 0.5, 2.0 * tol);
        close("torque", column(&h, row, "right_torque"), -1.0 / 6.0, 4.0 * tol);
        assert!(column(&h, row, "floor_fx").abs() < 1e-3 && column(&h, row, "right_fy").abs() < 1e-3);
    }
}

/// Regression: the state as built had no pressures until the first step evaluated it, so the
/// first snapshot and the first row of the probes read zero pressures and loads.
#[test]
fn the_first_row_has_the_pressure_of_the_state_as_built() {
    let (h, first, _) = series(&TANK_2D.replace("end_time = 0.4", "end_time = 0.025"), "first-row");
    close("p at half depth", column(&h, &first, "p_mid"), 0.5, 0.01);
    close("floor", column(&h, &first, "floor_fy"), -2.0, 0.01);
}

#[test]
fn still_water_loads_the_floor_of_a_round_tank_in_rz() {
    let text = TANK_2D
        .replace("\"2d\"", "\"rz\"")
        .replace("h_over_dx = 1.5", "h_over_dx = 1.2")
        // Ten rings across: the ring kernel is costly in the unoptimised test build.
        .replace("dx = 0.05", "dx = 0.1")
        .replace("max = [2.0, 1.0]", "max = [1.0, 1.0]")
        .replace("b = [2.0, 0.0]", "b = [1.0, 0.0]")
        .replace("a = [2.0, 0.0], b = [2.0, 1.5]", "a = [1.0, 0.0], b = [1.0, 1.5]")
        .replace("[[wall]]\nname = \"left\"\nsegment = { a = [0.0, 0.0], b = [0.0, 1.5], normal = [1.0, 0.0] }\n", "")
        .replace("[[output.probe]]\nkind = \"wall-force\"\nname = \"left\"\nwall = \"left\"\n", "")
        .replace("about = [2.0, 0.0]\n", "")
        .replace("at = [1.0, 0.5]", "at = [0.5, 0.5]");
    let (h, first, mean) = series(&text, "rz");
    assert_eq!(h, ["t", "p_mid", "floor_fz", "right_fz"]);
    for row in [&first, &mean] {
        // ρ g H π R² on the floor; the side wall's load is radial, its axial force zero.
        close("floor", column(&h, row, "floor_fz"), -std::f64::consts::PI, 0.01);
        assert!(column(&h, row, "right_fz").abs() < 1e-3, "{row:?}");
    }
}

#[test]
fn still_water_loads_the_floor_of_a_3d_tank() {
    let text = r#"[scene]
name = "still-3d"
dimension = "3d"
end_time = 0.2

[liquid]
rho0 = 1.0
c0 = 20.0
gravity = [0.0, 0.0, -1.0]

[scheme]
dx = 0.1
h_over_dx = 1.5
viscosity = { alpha = 0.02 }

[[block]]
box = { min = [0.0, 0.0, 0.0], max = [1.0, 1.0, 0.5] }
hydrostatic = true

[[wall]]
name = "tank"
tank = { min = [0.0, 0.0, 0.0], max = [1.0, 1.0, 1.0] }

[output]
interval = 0.0125

[[output.probe]]
kind = "wall-force"
name = "tank"
wall = "tank"
about = [0.5, 0.5, 0.0]
"#;
    let (h, first, mean) = series(text, "3d");
    assert_eq!(h, ["t", "tank_fx", "tank_fy", "tank_fz", "tank_tx", "tank_ty", "tank_tz"]);
    for row in [&first, &mean] {
        // The floor carries ρ g H A = 0.5; the four sides' loads cancel, and so do their
        // torques about the floor's centre.
        close("floor", column(&h, row, "tank_fz"), -0.5, 0.02);
        for c in ["tank_fx", "tank_fy", "tank_tx", "tank_ty", "tank_tz"] {
            assert!(column(&h, row, c).abs() < 2e-3, "{c}: {row:?}");
        }
    }
}

#[test]
fn a_wall_force_of_no_wall_or_about_a_point_in_rz_is_refused() {
    let refused = |text: &str, needle: &str| {
        let line = text.lines().position(|l| l.contains(needle)).unwrap() + 1;
        match load_str(text, "scene.toml", Path::new("."), &[]) {
            Err(SceneError::Invalid { line: l, message, .. }) => assert_eq!(l, line, "{message}"),
            other => panic!("{other:?}"),
        }
    };
    refused(&TANK_2D.replace("wall = \"left\"", "wall = \"lift\""), "wall = \"lift\"");
    let rz = TANK_2D.replace("\"2d\"", "\"rz\"");
    refused(&rz, "about = ");
}
