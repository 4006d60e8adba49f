//! The distributed run on one rank (the `Solo` transport, no MPI) is the plain solver's run,
//! bit for bit: the halo's frame, the partition and the migration change no sum's order.
//! (On 2–4 ranks under MPI: tests/ranks.rs, with the feature `mpi`.)

use sph::dispatch::{FromScene, SceneSolver};
use sph_core::eos::EquationOfState;
use sph_core::glam::DVec2;
use sph_core::kernel::{Kernel, PairKernel, QuinticSpline, WendlandC2};
use sph_core::material::Material;
use sph_core::terms::{FourtakasDiffusion, MolteniColagrossiDiffusion, MonaghanViscosity, MorrisViscosity, PairTerm};
use sph_core::{GhostSource, PairPass, Particles, Solver, Vector};
use sph_mpi::{Distributed, Solo, cases};
use std::sync::Arc;

/// The same solver with every pair visited from both sides (what a distributed run does).
fn both_sides<V: Vector, K: PairKernel<V>, E: EquationOfState, T: PairTerm<V>, G: GhostSource<V>, M: Material<V>>(
    s: Solver<V, K, E, T, G, M>,
) -> Solver<V, K, E, T, G, M> {
    let (p, mut c, e, t, g, m) = s.into_parts();
    c.pair_pass = PairPass::BothSides;
    Solver::with_material(p, c, e, t, g, m).unwrap()
}

/// The fluid's bits in id order: id, x, v, ρ, P.
fn bits<V: Vector>(p: &Particles<V>) -> Vec<u64> {
    let mut k: Vec<usize> = (0..p.n_fluid()).collect();
    k.sort_by_key(|&k| p.id[k]);
    let mut out = Vec::new();
    for k in k {
        out.push(p.id[k]);
        for a in 0..V::DIM {
            out.extend([p.x[k].get(a).to_bits(), p.v[k].get(a).to_bits()]);
        }
        out.extend([p.rho[k].to_bits(), p.p[k].to_bits()]);
    }
    out
}

#[test]
fn one_rank_is_the_plain_run_of_the_periodic_taylor_green_vortex_with_shifting() {
    let mut plain = both_sides(cases::taylor_green(24, true).unwrap());
    let mut dist = Distributed::new(cases::taylor_green(24, true).unwrap(), Arc::new(Solo)).unwrap();
    for _ in 0..23 {
        plain.step_towards(1.0).unwrap();
        dist.step_towards(1.0).unwrap();
    }
    assert_eq!(plain.time().to_bits(), dist.solver().time().to_bits());
    assert_eq!(bits(plain.particles()), bits(&dist.gather().unwrap()));
}

/// A scene file's solver with the file's types, as `sph::dispatch` builds it.
fn scene_solver<K: Kernel, A: FromScene<DVec2>, L: FromScene<DVec2>, D: FromScene<DVec2>>(
    file: &str,
    sets: &[&str],
) -> SceneSolver<DVec2, K, A, L, D> {
    let path = format!("{}/../sph/scenes/{file}", env!("CARGO_MANIFEST_DIR"));
    let sets: Vec<String> = sets.iter().map(|s| (*s).to_string()).collect();
    let scene = sph::load_file(path.as_ref(), &sets).unwrap();
    sph::dispatch::scene_solver::<DVec2, K, A, L, D>(&scene).unwrap().0
}

/// `steps` steps of the plain run (both sides) and of the one-rank distributed run.
fn same_steps<V: Vector, K: PairKernel<V>, T: PairTerm<V>, G: GhostSource<V>>(
    make: impl Fn() -> Solver<V, K, sph_core::eos::Tait, T, G>,
    steps: usize,
) {
    let mut plain = both_sides(make());
    let mut dist = Distributed::new(make(), Arc::new(Solo)).unwrap();
    for _ in 0..steps {
        plain.step_towards(f64::INFINITY).unwrap();
        dist.step_towards(f64::INFINITY).unwrap();
    }
    assert!(dist.solver().particles().len() > dist.solver().particles().n_fluid(), "the walls made ghosts");
    assert_eq!(plain.time().to_bits(), dist.solver().time().to_bits());
    assert_eq!(bits(plain.particles()), bits(&dist.gather().unwrap()));
}

#[test]
fn one_rank_is_the_plain_run_of_the_shipped_dam_break() {
    type Dam = SceneSolver<DVec2, WendlandC2, MonaghanViscosity<false>, (), FourtakasDiffusion<DVec2>>;
    same_steps(|| -> Dam { scene_solver("dam-break-2d.toml", &["scheme.dx=0.05"]) }, 45);
}

/// Another composition: the moving lid's cavity with laminar viscosity and Molteni and
/// Colagrossi's δ-SPH, here with the quintic spline.
#[test]
fn one_rank_is_the_plain_run_of_the_lid_driven_cavity_with_another_kernel() {
    let sets = ["scheme.dx=0.05", "scheme.kernel=\"quintic-spline\""];
    same_steps(
        || {
            scene_solver::<QuinticSpline, (), MorrisViscosity, MolteniColagrossiDiffusion>(
                "lid-driven-cavity-2d.toml",
                &sets,
            )
        },
        30,
    );
}
