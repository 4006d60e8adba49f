//! `cargo xtask figures --only gallery`: a picture of every shipped example scene, rendered
//! headlessly from the scene's own output.
//!
//! Each scene of `crates/sph/scenes/` runs through the `sph` command this workspace builds,
//! as shipped (`sph run SCENE.toml`, about three minutes for all fifteen on two cores), and its
//! VTK output is read back and drawn: four output times per scene, the
//! particles coloured by speed or pressure, the walls at their positions of that time, the
//! time in each panel's corner, the colour bar and the command and commit at the bottom. The
//! 2D dam break and the flap are also drawn as animations (GIF), the dam break's front is
//! plotted against Martin & Moyce's measurements, and the r–z column collapse
//! (`column-collapse-rz.toml`) is drawn as its meridional section and revolved into 3D, and the
//! 1D shock tube (`sod-shock-tube-1d.toml`) as its profiles against the exact solution
//! ([`tube`]). The book's gallery page shows them all; the tidy test
//! `the_gallery_shows_every_shipped_scene` keeps the page and the scenes in step.

mod raster;
mod tube;
mod view;

use crate::verify::plot::{Line, xy_plot};
use raster::{BLACK, Canvas, GREY};
use std::path::{Path, PathBuf};
use std::process::Command;
use view::{Camera, Frame, Map2};

// The VTK reader `sph`'s own tests use, compiled here from the same file (one body): the
// gallery reads what the command wrote without linking the command's library and its 90
// solver instantiations into xtask.
#[allow(dead_code)]
#[path = "../../../crates/sph/src/vtk.rs"]
mod vtk;

/// A shipped scene in the gallery.
struct Shot {
    /// The file under `crates/sph/scenes/`.
    file: &'static str,
    /// The point array that colours the particles.
    field: &'static str,
    /// The four output times drawn.
    times: [f64; 4],
    /// Also an animation of every `n`-th frame.
    animate: Option<usize>,
    /// How the particles are drawn.
    view: View,
}

/// How a shot draws its particles.
#[derive(Clone, Copy, Debug, PartialEq)]
enum View {
    /// 2D or 3D as they lie, fitted to the walls (to the particles where there are none).
    Scene,
    /// An r–z run of spacing `dx` as its meridional section (each ring at ±r), fitted to the
    /// particles: a body smaller than its walls (a bar on a wide anvil).
    Section { dx: f64 },
    /// 3D fitted to the particles, the walls left out (a solid in a box of symmetry planes).
    Body,
}

const SHOTS: [Shot; 13] = [
    Shot {
        file: "dam-break-2d.toml",
        field: "speed",
        times: [0.0, 1.0, 2.0, 4.0],
        animate: Some(1),
        view: View::Scene,
    },
    Shot { file: "dam-break-3d.toml", field: "speed", times: [0.0, 1.0, 2.0, 4.0], animate: None, view: View::Scene },
    Shot { file: "flap-2d.toml", field: "speed", times: [2.5, 5.0, 7.5, 10.0], animate: Some(2), view: View::Scene },
    Shot {
        file: "sloshing-tank-2d.toml",
        field: "speed",
        times: [2.5, 5.0, 7.5, 10.0],
        animate: None,
        view: View::Scene,
    },
    Shot {
        file: "dam-break-obstacle-2d.toml",
        field: "pressure",
        times: [0.5, 1.0, 1.5, 2.5],
        animate: None,
        view: View::Scene,
    },
    Shot {
        file: "lid-driven-cavity-2d.toml",
        field: "speed",
        times: [0.5, 2.0, 5.0, 20.0],
        animate: None,
        view: View::Scene,
    },
    Shot {
        file: "taylor-bar-rz.toml",
        field: "plastic_strain",
        times: [0.0, 16e-6, 40e-6, 80e-6],
        animate: None,
        view: View::Section { dx: 4e-4 },
    },
    Shot {
        file: "taylor-bar-3d.toml",
        field: "plastic_strain",
        times: [0.0, 16e-6, 40e-6, 80e-6],
        animate: None,
        view: View::Body,
    },
    Shot {
        file: "rubber-rings-2d.toml",
        field: "von_mises",
        times: [0.0, 30.0, 48.0, 80.0],
        animate: None,
        view: View::Scene,
    },
    Shot {
        file: "cantilever-2d.toml",
        field: "von_mises",
        times: [0.0, 0.02, 0.05, 0.2],
        animate: None,
        view: View::Scene,
    },
    Shot {
        file: "sedov-blast-rz.toml",
        field: "density",
        times: [0.00669, 0.02007, 0.04014, 0.0669],
        animate: None,
        view: View::Section { dx: 0.01 },
    },
    Shot {
        file: "noh-implosion-rz.toml",
        field: "density",
        times: [0.09, 0.21, 0.39, 0.6],
        animate: None,
        view: View::Section { dx: 0.025 },
    },
    Shot {
        file: "sedov-blast-2d.toml",
        field: "density",
        times: [0.01215, 0.03645, 0.0729, 0.1215],
        animate: None,
        view: View::Scene,
    },
];

/// Panel width in pixels.
const PANEL: usize = 400;

/// Renders every gallery picture into `out`; `stamp` goes at the bottom of each.
pub fn run(out: &Path, stamp: &str) -> Result<(), String> {
    let root = crate::verify::workspace_root();
    let sph = build_sph(&root)?;
    for shot in &SHOTS {
        let name = shot.file.trim_end_matches(".toml");
        let dir = out.join("run").join(name);
        let started = std::time::Instant::now();
        run_sph(&sph, &root.join("crates/sph/scenes").join(shot.file), &[], &dir)?;
        eprintln!("gallery: {name} run in {:.1} s", started.elapsed().as_secs_f64());
        let mut frames = read_run(&dir, name, shot.field)?;
        if let View::Section { dx } = shot.view {
            // A ring's m/ρ is its whole volume, 2π r dx², not dx².
            frames.iter_mut().for_each(|f| f.dx = dx);
        }
        let picked: Vec<&Frame> = shot.times.iter().map(|&t| nearest(&frames, t)).collect();
        let label = shot.field;
        let range = range(&picked, label);
        let three_d = frames[0].points.iter().any(|p| p[2] != 0.0);
        let stills: Vec<Canvas> = if let View::Section { dx } = shot.view {
            // The body's extent: r from the axis, z from its lowest ring (a bar on its anvil
            // starts at z = 0, a ball about the origin below it).
            let (r, z0, z1) = picked
                .iter()
                .flat_map(|f| &f.points)
                .fold((0.0f64, f64::INFINITY, f64::NEG_INFINITY), |m, p| (m.0.max(p[0]), m.1.min(p[1]), m.2.max(p[1])));
            let z0 = z0.min(0.0);
            let (lo, hi) = ([-r - 2.0 * dx, z0 - 2.0 * dx], [r + 2.0 * dx, z1 + 2.0 * dx]);
            let width = PANEL / 2;
            let height = ((width as f64 - 24.0) * (hi[1] - lo[1]) / (hi[0] - lo[0]) + 24.0).clamp(100.0, 420.0);
            let size = (width, height as usize);
            let map = Map2::fit(lo, hi, size, 12.0);
            panels(&picked, size, |c, f| view::draw_meridional(c, &map, f, range))
        } else if shot.view == View::Body {
            let camera = Camera { az: 0.6, el: 0.35 };
            panels(&picked, (PANEL / 2, 3 * PANEL / 4), |c, f| {
                let pts: Vec<([f64; 3], f64)> = f.points.iter().copied().zip(f.value.iter().copied()).collect();
                view::draw3(c, camera, &pts, f.dx, &[], range);
            })
        } else if three_d {
            let camera = Camera { az: 0.35, el: 0.45 };
            panels(&picked, (PANEL, 3 * PANEL / 4), |c, f| {
                let pts: Vec<([f64; 3], f64)> = f.points.iter().copied().zip(f.value.iter().copied()).collect();
                view::draw3(c, camera, &pts, f.dx, &f.walls, range);
            })
        } else {
            let (lo, hi) = view::bounds2(&picked);
            let map_size = panel_size(lo, hi);
            let map = Map2::fit(lo, hi, map_size, 16.0);
            panels(&picked, map_size, |c, f| view::draw2(c, &map, f, range))
        };
        write(&out.join(format!("{name}.png")), &grid(&stills, label, range, stamp).png()?)?;
        if let Some(every) = shot.animate {
            let all: Vec<&Frame> = frames.iter().step_by(every).collect();
            let (lo, hi) = view::bounds2(&all);
            let size = panel_size(lo, hi);
            let map = Map2::fit(lo, hi, size, 16.0);
            let gif_frames: Vec<Canvas> = panels(&all, size, |c, f| view::draw2(c, &map, f, range))
                .into_iter()
                .map(|c| grid(&[c], label, range, stamp))
                .collect();
            write(&out.join(format!("{name}.gif")), &raster::gif(&gif_frames, 10 * every as u16)?)?;
        }
        if name == "dam-break-2d" {
            front_plot(&dir, &out.join("dam-break-2d-front.svg"))?;
        }
    }
    column_collapse(&sph, &root, out, stamp)?;
    tube::shock_tube(&sph, &root, out, stamp).map(|_| ())
}

/// `sph run FILE --set SETS… --out DIR --quiet`, an error if it fails.
fn run_sph(sph: &Path, file: &Path, sets: &[String], dir: &Path) -> Result<(), String> {
    let mut cmd = Command::new(sph);
    cmd.arg("run").arg(file);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let status = cmd.arg("--out").arg(dir).arg("--quiet").status().map_err(|e| format!("{}: {e}", sph.display()))?;
    if !status.success() {
        return Err(format!("sph run {} failed", file.display()));
    }
    Ok(())
}

/// Builds the `sph` command in release and returns its path.
fn build_sph(root: &Path) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "-p", "sph"])
        .current_dir(root)
        .status()
        .map_err(|e| format!("cargo build -p sph: {e}"))?;
    if !status.success() {
        return Err("cargo build --release -p sph failed".into());
    }
    Ok(root.join("target/release/sph"))
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), String> {
    std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))
}

/// The named array of `arrays`, or an error naming the file.
fn array<'a>(arrays: &'a vtk::Arrays, name: &str, path: &Path) -> Result<&'a [f64], String> {
    arrays
        .iter()
        .find(|(n, _, _)| n == name)
        .map(|(_, _, v)| v.as_slice())
        .ok_or_else(|| format!("{}: no `{name}` array", path.display()))
}

/// Every output time of the run in `dir`: particles, `field` and the walls.
fn read_run(dir: &Path, name: &str, field: &str) -> Result<Vec<Frame>, String> {
    let entries = vtk::read_collection(&dir.join(format!("{name}.pvd")))?;
    let mut frames = Vec::new();
    for (t, file, part) in entries.iter().filter(|e| e.2 == 0) {
        let path = dir.join(file);
        let (_, arrays) = vtk::read_particles(&path)?;
        let pts = array(&arrays, "Points", &path)?;
        let (m, rho) = (array(&arrays, "mass", &path)?, array(&arrays, "density", &path)?);
        let points: Vec<[f64; 3]> = pts.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let dim = if points.iter().any(|p| p[2] != 0.0) { 3.0 } else { 2.0 };
        let dx = m.first().zip(rho.first()).map_or(0.0, |(m, r)| (m / r).powf(1.0 / dim));
        let walls = match entries.iter().find(|e| e.2 == part + 1 && e.0 == *t) {
            Some((_, w, _)) => read_walls(&dir.join(w))?,
            None => Vec::new(),
        };
        frames.push(Frame { time: *t, points, value: array(&arrays, field, &path)?.to_vec(), dx, walls });
    }
    if frames.is_empty() {
        return Err(format!("{}: no particle snapshots", dir.display()));
    }
    Ok(frames)
}

/// The wall polylines of a `.vtp`: its lines, then its polygons closed.
fn read_walls(path: &Path) -> Result<Vec<Vec<[f64; 3]>>, String> {
    let (_, arrays) = vtk::read_particles(path)?;
    let pts = array(&arrays, "Points", path)?;
    let cells: Vec<&[f64]> =
        arrays.iter().filter(|(n, _, _)| n == "connectivity" || n == "offsets").map(|a| &a.2[..]).collect();
    let mut out = Vec::new();
    for (pair, closed) in cells.chunks_exact(2).zip([false, true]) {
        let mut start = 0usize;
        for &end in pair[1] {
            let mut line: Vec<[f64; 3]> = pair[0][start..end as usize]
                .iter()
                .map(|&k| k as usize)
                .map(|k| [pts[3 * k], pts[3 * k + 1], pts[3 * k + 2]])
                .collect();
            if closed && let Some(&first) = line.first() {
                line.push(first);
            }
            out.push(line);
            start = end as usize;
        }
    }
    Ok(out)
}

/// The frame whose time is nearest `t`.
fn nearest(frames: &[Frame], t: f64) -> &Frame {
    frames.iter().min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs())).unwrap_or(&frames[0])
}

/// The colour range of `field` over `frames`: from 0 (speed) or the 1st percentile to the
/// 99th, so a few splashing particles do not wash the picture out.
fn range(frames: &[&Frame], field: &str) -> (f64, f64) {
    let mut v: Vec<f64> = frames.iter().flat_map(|f| f.value.iter().copied()).filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v.get(((v.len().saturating_sub(1)) as f64 * q) as usize).copied().unwrap_or(0.0);
    let lo = if field == "speed" { 0.0 } else { at(0.01) };
    let hi = at(0.99);
    if hi > lo { (lo, hi) } else { (lo, lo + 1.0) }
}

/// A panel `PANEL` wide with the box's aspect (at most 3/4 as high).
fn panel_size(lo: [f64; 2], hi: [f64; 2]) -> (usize, usize) {
    let aspect = ((hi[1] - lo[1]) / (hi[0] - lo[0]).max(1e-12)).clamp(0.2, 1.0);
    (PANEL, ((PANEL as f64 - 32.0) * aspect + 32.0).round().min(0.75 * PANEL as f64) as usize)
}

/// One `size` canvas per frame, drawn by `draw`, with the frame's time top left.
fn panels(frames: &[&Frame], size: (usize, usize), draw: impl Fn(&mut Canvas, &Frame)) -> Vec<Canvas> {
    frames
        .iter()
        .map(|f| {
            let mut c = Canvas::new(size.0, size.1);
            draw(&mut c, f);
            // Two decimals, or three digits for a run of microseconds (the Taylor bars).
            let t =
                if f.time != 0.0 && f.time.abs() < 0.01 { format!("{:.2e}", f.time) } else { format!("{:.2}", f.time) };
            c.text(6, 6, &format!("t = {t}"), BLACK, 1);
            c
        })
        .collect()
}

/// Panels two to a row, then the colour bar and the stamp.
fn grid(panels: &[Canvas], label: &str, range: (f64, f64), stamp: &str) -> Canvas {
    let (pw, ph) = (panels[0].width, panels[0].height);
    let cols = panels.len().min(2);
    let rows = panels.len().div_ceil(cols);
    let gap = 6;
    let width = cols * pw + (cols - 1) * gap;
    // The stamp on as many lines as the width needs, broken after a " · ".
    let mut lines = vec![String::new()];
    for (k, part) in stamp.split(" · ").enumerate() {
        let last = lines.len() - 1;
        let joined = if k == 0 { part.to_string() } else { format!("{} · {part}", lines[last]) };
        if k > 0 && 8 * joined.chars().count() + 12 > width {
            lines.push(part.to_string());
        } else {
            lines[last] = joined;
        }
    }
    let mut c = Canvas::new(width, rows * ph + (rows - 1) * gap + 24 + 10 * lines.len());
    for (k, p) in panels.iter().enumerate() {
        let (x, y) = ((k % cols) * (pw + gap), (k / cols) * (ph + gap));
        c.blit(p, x, y);
        c.rect((x as i64, y as i64), (x as i64 + pw as i64 - 1, y as i64), raster::LIGHT);
        c.rect((x as i64, (y + ph) as i64 - 1), (x as i64 + pw as i64 - 1, (y + ph) as i64 - 1), raster::LIGHT);
    }
    let y = (rows * ph + (rows - 1) * gap) as i64 + 4;
    c.colour_bar((6, y), (120, 10), label, range);
    for (k, line) in lines.iter().enumerate() {
        c.text(6, y + 16 + 10 * k as i64, line, GREY, 1);
    }
    c
}

/// Martin & Moyce (1952), their Fig. 3, the column of n² = 2 and a = 2.25 in: the front
/// z/a against t √(2g/a), as digitised in PySPH's `db_exp_data.py`.
const MARTIN_MOYCE: [(f64, f64); 15] = [
    (0.832, 1.217),
    (1.219, 1.474),
    (1.997, 2.292),
    (2.547, 2.995),
    (3.345, 4.134),
    (4.034, 4.944),
    (4.418, 5.881),
    (5.091, 6.980),
    (5.685, 7.945),
    (6.306, 8.966),
    (6.822, 9.986),
    (7.439, 10.963),
    (8.031, 11.977),
    (8.633, 13.005),
    (9.237, 13.970),
];

/// The dam break's front (its `x_front` probe, a = g = 1) against Martin & Moyce, until it
/// reaches the far wall at x = 4a.
fn front_plot(dir: &Path, path: &Path) -> Result<(), String> {
    let series = std::fs::read_to_string(dir.join("series.csv")).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut lines = series.lines();
    let head: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).ok_or_else(|| format!("series.csv: no `{n}` column"));
    let (kt, kx) = (col("t")?, col("x_front")?);
    let ours: Vec<(f64, f64)> = lines
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|x| x.parse().ok()).collect();
            Some((v.get(kt)? * 2f64.sqrt(), *v.get(kx)?))
        })
        .filter(|&(_, z)| z < 3.99)
        .collect();
    let reference: Vec<(f64, f64)> = MARTIN_MOYCE.iter().copied().filter(|&(_, z)| z <= 4.0).collect();
    xy_plot(
        path,
        "2D dam break: the front on the floor",
        "T = t √(2g/a)",
        "Z = x_front / a",
        &[
            Line { label: "sph, dam-break-2d.toml (a/dx = 40)".into(), points: ours, markers: false },
            Line { label: "Martin & Moyce 1952 (n² = 2, a = 2.25 in)".into(), points: reference, markers: true },
        ],
        false,
        false,
    )
    .map_err(|e| e.to_string())
}

/// The r–z column collapse (`column-collapse-rz.toml`, run by `sph` as shipped): its
/// meridional section and the same rings revolved.
fn column_collapse(sph: &Path, root: &Path, out: &Path, stamp: &str) -> Result<(), String> {
    let name = "column-collapse-rz";
    let dir = out.join("run").join(name);
    let file = root.join("crates/sph/scenes").join(format!("{name}.toml"));
    // The file's spacing, given again so that the drawn ring size is the run's (a ring's
    // m/ρ is its whole volume, 2π r dx², not dx²).
    let dx = 0.05;
    run_sph(sph, &file, &[format!("scheme.dx={dx}")], &dir)?;
    let a = 1.0;
    let mut frames = read_run(&dir, name, "speed")?;
    for f in &mut frames {
        f.dx = dx;
    }
    let picked: Vec<&Frame> = [0.0, 0.6, 1.2, 2.0].iter().map(|&t| nearest(&frames, t)).collect();
    let range = range(&picked, "speed");
    let (lo, hi) = ([-4.0 * a, 0.0], [4.0 * a, 2.0 * a]);
    let size = (PANEL, 140);
    let map = Map2::fit(lo, hi, size, 12.0);
    let section = panels(&picked, size, |c, f| view::draw_meridional(c, &map, f, range));
    write(&out.join(format!("{name}.png")), &grid(&section, "speed", range, stamp).png()?)?;
    let camera = Camera { az: 0.25, el: 0.5 };
    let revolved = panels(&picked, (PANEL, 3 * PANEL / 5), |c, f| {
        let pts = view::revolve(f, 0.0, 1.5 * std::f64::consts::PI);
        view::draw3(c, camera, &pts, dx, &[view::circle(4.0 * a, 0.0)], range);
    });
    write(&out.join(format!("{name}-revolved.png")), &grid(&revolved, "speed", range, stamp).png()?)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_collection_reads_its_times_parts_and_files() {
        let dir = std::env::temp_dir().join(format!("gallery-pvd-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let pvd = dir.join("x.pvd");
        vtk::collection(&pvd, &[(0.0, "p0.vtu".into(), 0), (0.0, "w0.vtp".into(), 1), (0.5, "p1.vtu".into(), 0)])
            .unwrap();
        let c = vtk::read_collection(&pvd).unwrap();
        assert_eq!(c, [(0.0, "p0.vtu".to_string(), 0), (0.0, "w0.vtp".into(), 1), (0.5, "p1.vtu".into(), 0)]);
        // Walls: a line of two points and a closed triangle.
        let vtp = dir.join("w.vtp");
        let (o, x, y) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        vtk::walls(&vtp, &[vec![o, x]], &[vec![o, x, y]]).unwrap();
        assert_eq!(read_walls(&vtp).unwrap(), [vec![o, x], vec![o, x, y, o]]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_narrow_picture_breaks_its_stamp_over_lines() {
        let one = grid(&[Canvas::new(100, 50)], "v", (0.0, 1.0), "aaaa · bbbb · cccc");
        assert_eq!(one.height, 50 + 24 + 20);
        let wide = grid(&[Canvas::new(300, 50)], "v", (0.0, 1.0), "aaaa · bbbb · cccc");
        assert_eq!(wide.height, 50 + 24 + 10);
    }

    #[test]
    fn the_colour_range_ignores_the_fastest_percent() {
        let mut f = Frame { value: (0..100).map(f64::from).collect(), ..Frame::default() };
        f.value[99] = 1e9;
        assert_eq!(range(&[&f], "speed"), (0.0, 98.0));
        assert_eq!(range(&[&f], "pressure"), (0.0, 98.0));
    }
}
