//! The material seam, proved with a material written here and nowhere else: a passive
//! tensor carried with the fluid's rotation (a Jaumann rate), one extra tensor field per
//! particle, runs through both integrators, re-sorts, a rotating wall (whose ghosts carry the
//! tensor mirrored), checkpoint and restart, and the health check, with no edit to the solver.
//!
//! The flow is a fluid turning rigidly with a drum that spins at Ω: the velocity is linear,
//! so the renormalised velocity gradient is exact and the spin is `W = Ω [[0, −1], [1, 0]]`
//! everywhere. A tensor carried with it is `A(t) = R(Ωt) A₀ Rᵀ(Ωt)`: `dA/dt = W A − A W`
//! (with `Ṙ = W R`). Each particle starts with a tensor that depends on where it starts, so
//! a state that did not travel with its particle through a re-sort would be found out.

use sph_core::eos::LinearEos;
use sph_core::glam::{DMat2, DVec2};
use sph_core::kernel::{PairKernel, QuinticSpline};
use sph_core::material::{Material, ParticleAt, State, mirror_tensor};
use sph_core::terms::{Continuity, SigmaTwo, StressDivergence};
use sph_core::{
    GhostSource, Integrator, Matrix, NoGhosts, ParticleInit, Particles, Solver, SolverConfig, SphError, lattice,
};
use sph_walls::{Circle, GhostDensity, Motion, Slip, WallBody, Walls};

/// A 2 × 2 tensor per particle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Tensor(DMat2);

impl State<DVec2> for Tensor {
    const FIELDS: &'static [&'static str] = &["a_xx", "a_xy", "a_yx", "a_yy"];
    fn component(&self, k: usize) -> f64 {
        self.0.get(k / 2, k % 2)
    }
    fn from_components(c: &[f64]) -> Self {
        Tensor(DMat2::from_fn(|r, col| c[2 * r + col]))
    }
    fn advance(&self, rate: &Self, dt: f64) -> Self {
        Tensor(self.0 + rate.0 * dt)
    }
    fn mirror(&self, q: &DMat2) -> Self {
        Tensor(mirror_tensor::<DVec2>(&self.0, q))
    }
}

/// An inviscid fluid (`σ = −P I`) carrying a passive tensor with the Jaumann rate
/// `dA/dt = W A − A W`, `W = (L − Lᵀ)/2`.
#[derive(Clone, Copy, Debug)]
struct PassiveTensor;

impl Material<DVec2> for PassiveTensor {
    type State = Tensor;
    const NEEDS_VELOCITY_GRADIENT: bool = true;
    fn evaluate(&self, at: &ParticleAt<'_, DVec2, Tensor>) -> (DMat2, Tensor) {
        let l = at.velocity_gradient;
        let w = (l - l.transpose()) * 0.5;
        let a = at.state.0;
        (DMat2::IDENTITY * -at.p, Tensor(w * a - a * w))
    }
}

const OMEGA: f64 = 1.0;
const C0: f64 = 20.0;
type K = QuinticSpline;
type Seam = Solver<DVec2, K, LinearEos, (Continuity<SigmaTwo>, StressDivergence), Walls<DVec2>, PassiveTensor>;

/// The tensor a particle starts with at `x` (anisotropic everywhere, so that it shows the
/// rotation).
fn a0(x: DVec2) -> DMat2 {
    DMat2::from_cols(DVec2::new(2.0 + x.x, x.y), DVec2::new(0.5 * x.y, -x.x))
}

/// The drum of radius 1 spinning at Ω, the fluid turning with it in centrifugal balance, and
/// each particle's tensor `a0` of where it starts.
fn drum(integrator: Integrator) -> (Seam, Vec<DVec2>) {
    let dx = 1.0 / 12.0;
    let init: Vec<_> = lattice::regular(DVec2::splat(-1.0), DVec2::splat(1.0), dx)
        .unwrap()
        .into_iter()
        .filter(|x| x.length() <= 1.0 - 0.5 * dx)
        .map(|x| {
            // Centrifugal balance through the linear EOS: c0² dρ/dr = ρ Ω² r.
            let rho = (0.5 * OMEGA * OMEGA * x.length_squared() / (C0 * C0)).exp();
            ParticleInit { x, v: DVec2::new(-x.y, x.x) * OMEGA, m: dx * dx * rho, rho, h: 1.2 * dx, u: 0.0 }
        })
        .collect();
    let start: Vec<DVec2> = init.iter().map(|p| p.x).collect();
    let wall = Circle::new("drum", DVec2::ZERO, 1.0, true).unwrap();
    let density = GhostDensity::Tait { rho0: 1.0, c0: C0, gamma: 1.0 };
    let walls = Walls::new(<K as PairKernel<DVec2>>::CUTOFF, DVec2::ZERO, density)
        .unwrap()
        .with_body(WallBody::new("drum", Motion::spin(DVec2::ZERO, OMEGA), Slip::FreeSlip).with_wall(wall));
    let config = SolverConfig { integrator, resort_interval: 3, ..SolverConfig::default() };
    let eos = LinearEos::new(1.0, C0, 0.0).unwrap();
    let particles = Particles::from_init(&init).unwrap();
    let terms = (Continuity(SigmaTwo), StressDivergence);
    let mut s = Solver::with_material(particles, config, eos, terms, walls, PassiveTensor).unwrap();
    for (a, x) in s.state_mut().iter_mut().zip(&start) {
        *a = Tensor(a0(*x));
    }
    (s, start)
}

/// The distance of the fluid particles' tensors from `R(Ωt) A₀ Rᵀ(Ωt)` (Frobenius norm):
/// the largest in the interior (r < 0.6, away from the wall layer, where the flow is
/// rigid to a few per cent) and the RMS over all; and the RMS distance of the tensors from
/// the unrotated `A₀` (how far they have turned).
fn tensor_errors(s: &Seam, start: &[DVec2]) -> (f64, f64, f64) {
    let r = DMat2::from_angle(OMEGA * s.time());
    let p = s.particles();
    let frob2 = |m: DMat2| m.to_cols_array().iter().map(|x| x * x).sum::<f64>();
    let (mut interior, mut all, mut turned) = (0.0f64, 0.0, 0.0);
    for k in 0..p.n_fluid() {
        let a0 = a0(start[p.id[k] as usize]);
        let a = s.state()[k].0;
        let e = frob2(a - r * a0 * r.transpose());
        if p.x[k].length() < 0.6 {
            interior = interior.max(e.sqrt());
        }
        all += e;
        turned += frob2(a - a0);
    }
    let n = p.n_fluid() as f64;
    (interior, (all / n).sqrt(), (turned / n).sqrt())
}

/// The state bits of every fluid particle, with the particles' own.
fn bits(s: &Seam) -> Vec<u64> {
    let p = s.particles();
    let mut out = vec![s.time().to_bits(), s.step_count()];
    for k in 0..p.n_fluid() {
        out.extend([p.id[k], p.x[k].x.to_bits(), p.x[k].y.to_bits(), p.v[k].x.to_bits(), p.rho[k].to_bits()]);
        out.extend(s.state()[k].0.to_cols_array().map(f64::to_bits));
    }
    out
}

/// Both integrators carry the tensor with the rotation through an eighth of a turn, with
/// re-sorts every three steps: every particle's tensor is its own start tensor rotated (to
/// the few per cent by which the SPH flow departs from rigid rotation: a wrong sign, a lost
/// half step or a state that stayed behind at a re-sort is off by O(1)).
#[test]
fn a_passive_tensor_turns_with_the_fluid_in_both_integrators() {
    for integrator in [Integrator::Leapfrog, Integrator::PredictorCorrector] {
        let (mut s, start) = drum(integrator);
        s.run_until(0.25 * core::f64::consts::PI / OMEGA, |_| {}).unwrap();
        let (interior, rms, turned) = tensor_errors(&s, &start);
        assert!(s.step_count() > 20, "{integrator:?}: {} steps", s.step_count());
        assert!(turned > 1.0, "{integrator:?}: the tensors did not turn ({turned})");
        eprintln!("{integrator:?}: interior {interior}, RMS {rms}, turned {turned}");
        assert!(
            interior < 5e-2 && rms < 0.1,
            "{integrator:?}: tensors off their rotation by {interior} (interior), {rms} (RMS)"
        );
    }
}

/// Each ghost carries its source's tensor seen through its mirror: a drum's ghost at the
/// mirror image of `x_i` mirrors through the radial normal `n = x_i/|x_i|`.
#[test]
fn ghosts_carry_the_mirrored_state() {
    let (mut s, _) = drum(Integrator::Leapfrog);
    s.evaluate().unwrap();
    let p = s.particles();
    let nf = p.n_fluid();
    assert!(p.len() > nf + 20, "the drum made {} ghosts", p.len() - nf);
    assert_eq!(s.state().len(), p.len());
    let images = s.ghosts().images();
    for g in 0..p.len() - nf {
        let src = images[g].source;
        let n = p.x[src].normalize();
        let q = DMat2::IDENTITY - DMat2::from_cols(n * n.x, n * n.y) * 2.0;
        let want = mirror_tensor::<DVec2>(&s.state()[src].0, &q);
        let got = s.state()[nf + g].0;
        assert!((got - want).abs().to_cols_array().iter().all(|d| *d < 1e-12), "ghost {g}: {got:?} against {want:?}");
    }
}

/// A run stopped, checkpointed (the tensors and their rates with the particles) and
/// restored into a new solver continues with bitwise the state of the uninterrupted run, in
/// both integrators, across re-sorts.
#[test]
fn restart_with_state_is_bitwise_identical() {
    for integrator in [Integrator::Leapfrog, Integrator::PredictorCorrector] {
        let (mut straight, _) = drum(integrator);
        for _ in 0..20 {
            straight.step(None).unwrap();
        }
        let (mut first, _) = drum(integrator);
        for _ in 0..8 {
            first.step(None).unwrap();
        }
        let cp = first.checkpoint();
        assert_eq!(cp.state.len(), cp.particles.n_fluid());
        let (mut second, _) = drum(integrator);
        second.restore(&cp).unwrap();
        for _ in 8..20 {
            second.step(None).unwrap();
        }
        assert_eq!(bits(&second), bits(&straight), "{integrator:?}");
    }
}

/// A non-finite tensor is caught by the health check, which names the component and the
/// particle.
#[test]
fn the_health_check_names_a_non_finite_tensor_component() {
    let (mut s, _) = drum(Integrator::Leapfrog);
    s.step(None).unwrap();
    let id = s.particles().id[7];
    s.state_mut()[7].0.y_axis.x = f64::NAN;
    match s.check_health() {
        Err(SphError::Diverged { field, id: got, .. }) => assert_eq!((field, got), ("a_xy", id)),
        other => panic!("expected a divergence naming a_xy, got {other:?}"),
    }
}

/// A plain fluid keeps no state; a material with state needs a ghost source that records its
/// images (this one, a wrapper that hides them, refuses to).
#[test]
fn a_plain_fluid_keeps_no_state_and_a_stateful_material_needs_images() {
    #[derive(Debug)]
    struct Opaque(Walls<DVec2>);
    impl GhostSource<DVec2> for Opaque {
        fn generate(&mut self, time: f64, particles: &mut Particles<DVec2>) -> sph_core::Result<()> {
            self.0.generate(time, particles)
        }
    }
    let init = [ParticleInit { x: DVec2::ZERO, v: DVec2::ZERO, m: 1.0, rho: 1.0, h: 0.1, u: 0.0 }];
    let eos = LinearEos::new(1.0, C0, 0.0).unwrap();
    let p = Particles::from_init(&init).unwrap();
    let walls = Walls::new(3.0, DVec2::ZERO, GhostDensity::Mirror).unwrap();
    let terms = (Continuity(SigmaTwo),);
    let plain = Solver::<DVec2, K, _, _, _>::new(p.clone(), SolverConfig::default(), eos, terms, NoGhosts).unwrap();
    assert!(plain.state().is_empty());
    let refused = Solver::<DVec2, K, _, _, _, _>::with_material(
        p,
        SolverConfig::default(),
        eos,
        terms,
        Opaque(walls),
        PassiveTensor,
    );
    assert!(matches!(refused, Err(SphError::GhostImages { .. })), "{:?}", refused.err());
}
