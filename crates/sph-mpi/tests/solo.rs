//! The distributed run on one rank (the `Solo` transport, no MPI) is the plain solver's run,
//! bit for bit: the halo's frame, the partition and the migration change no sum's order.
//! (On 2–4 ranks under MPI: tests/ranks.rs, with the feature `mpi`.)

use sph_core::eos::EquationOfState;
use sph_core::kernel::PairKernel;
use sph_core::material::Material;
use sph_core::terms::PairTerm;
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

#[test]
fn one_rank_is_the_plain_run_of_the_shipped_dam_break() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../sph/scenes/dam-break-2d.toml");
    let scene = sph::load_file(path.as_ref(), &["scheme.dx=0.05".into()]).unwrap();
    let two = |s: cases::SceneRun| match s {
        cases::SceneRun::Two(s, _) => s,
        cases::SceneRun::Three(..) => panic!("a 2D scene"),
    };
    let mut plain = both_sides(two(cases::scene(&scene).unwrap()));
    let mut dist = Distributed::new(two(cases::scene(&scene).unwrap()), Arc::new(Solo)).unwrap();
    for _ in 0..45 {
        plain.step_towards(4.0).unwrap();
        dist.step_towards(4.0).unwrap();
    }
    assert!(dist.solver().particles().len() > dist.solver().particles().n_fluid(), "the walls made ghosts");
    assert_eq!(plain.time().to_bits(), dist.solver().time().to_bits());
    assert_eq!(bits(plain.particles()), bits(&dist.gather().unwrap()));
}

#[test]
fn a_scene_with_choices_the_runner_does_not_compile_is_refused_by_key() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../sph/scenes/lid-driven-cavity-2d.toml");
    let scene = sph::load_file(path.as_ref(), &[]).unwrap();
    let err = cases::scene(&scene).err().unwrap().to_string();
    assert!(err.contains("scheme."), "{err}");
}
