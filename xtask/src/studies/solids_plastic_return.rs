//! `solids/plastic-return`: a homogeneous deformation driven through yield, unloaded and
//! yielded in reverse; the stress path of `ElasticPlastic` against the exact J2 solution.

use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::{DMat2, DMat3, DVec2, DVec3};
use sph_core::material::{ElasticPlastic, FlowStress, JohnsonCook, LinearHardening, Material, SolidState, State};
use sph_core::{Matrix, Vector};

pub const STUDY: Study = Study {
    id: "solids/plastic-return",
    description: "J2 radial return (docs solids.md §5): a homogeneous strain-rate history (load through yield, unload, yield in reverse) applied to ElasticPlastic through its Jaumann rate, state update and return, in 1D uniaxial strain, 2D plane strain and 3D, linear hardening (copper: G = 43.3 GPa, σ_y = 400 MPa, H = 100 MPa) and Johnson–Cook: stress and plastic strain against the exact solution of proportional loading at every step, to round-off (≤ 1e-12 of σ_y), with steps that cross the yield surface inside a step.",
    full_only: false,
    run,
};

const G: f64 = 43.33e9;
const SIGMA_Y: f64 = 400e6;
const H: f64 = 100e6;
/// Strain rate (1/s) and the step: 40 steps reach yield (ε_y ≈ 3e-3) part-way through a step.
const RATE: f64 = 1.0e3;
const DT: f64 = 0.0773e-6;

/// The exact path of proportional loading for a signed equivalent strain history `e`: the
/// signed equivalent stress `τ` (`q = |τ|`) and the plastic strain, phase by phase (an
/// elastic start, then on the surface `τ = 3G(e − e_p)` with `|τ| = σ_y(ε_p)`, solved by
/// bisection, independent of the code under test).
struct ExactJ2<Y: FlowStress> {
    flow: Y,
    eps_p: f64,
    tau: f64,
    e: f64,
}

impl<Y: FlowStress> ExactJ2<Y> {
    fn new(flow: Y) -> Self {
        Self { flow, eps_p: 0.0, tau: 0.0, e: 0.0 }
    }
    /// Moves the equivalent strain monotonically to `e`.
    fn strain_to(&mut self, e: f64) {
        let trial = self.tau + 3.0 * G * (e - self.e);
        self.e = e;
        if trial.abs() <= self.flow.flow_stress(self.eps_p) {
            self.tau = trial;
            return;
        }
        // On the surface: |trial| − 3G Δ = σ_y(ε_p + Δ), Δ > 0, by bisection to the last bit.
        let f = |d: f64| trial.abs() - 3.0 * G * d - self.flow.flow_stress(self.eps_p + d);
        let (mut lo, mut hi) = (0.0, trial.abs() / (3.0 * G));
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 { lo = mid } else { hi = mid }
        }
        let d = 0.5 * (lo + hi);
        self.eps_p += d;
        self.tau = trial.signum() * (trial.abs() - 3.0 * G * d);
    }
}

/// The deviatoric direction `N` (`q(τN) = |τ|`) and the equivalent strain rate of `L`
/// (`√(2/3 d′:d′)`, out-of-plane components included).
fn direction<V: Vector>(l: &V::Matrix) -> (V::Matrix, f64) {
    let d = (*l + l.transpose()) * 0.5;
    let tr = d.trace();
    let dev = d - V::Matrix::identity() * (tr / 3.0);
    let out = (3 - V::DIM) as f64 * (tr / 3.0) * (tr / 3.0);
    let norm = (dev.ddot(&dev) + out).sqrt();
    (dev * ((2.0f64 / 3.0).sqrt() / norm), (2.0f64 / 3.0).sqrt() * norm)
}

/// Drives the material through the history `phases` (signed multiples of `RATE`, each for
/// `steps` steps) with the velocity gradient `l0 · sign`; returns the largest deviation of
/// `S` (entry-wise, against `τN`) and of `ε_p` (against the exact `ε_p`), relative to `σ_y`
/// and to the final `ε_p`, and the final `ε_p`.
fn drive<V: Vector, Y: FlowStress>(flow: Y, l0: V::Matrix, phases: &[(f64, usize)]) -> (f64, f64, f64) {
    let material = ElasticPlastic::new(G, flow).unwrap();
    let (n, edot) = direction::<V>(&l0);
    let mut exact = ExactJ2::new(flow);
    let mut s = SolidState::<V>::default();
    let (mut worst_s, mut worst_ep) = (0.0f64, 0.0f64);
    let mut e = 0.0;
    for &(sign, steps) in phases {
        let l = l0 * sign;
        for _ in 0..steps {
            let rate = SolidState {
                deviator: sph_core::material::jaumann_rate::<V>(G, &l, 0.0, &s.deviator),
                plastic_strain: 0.0,
            };
            s = State::<V>::advance(&s, &rate, DT);
            Material::<V>::constrain(&material, &mut s);
            e += sign * edot * DT;
            exact.strain_to(e);
            let want = n * exact.tau;
            for r in 0..V::DIM {
                for c in 0..V::DIM {
                    worst_s = worst_s.max((s.deviator.get(r, c) - want.get(r, c)).abs() / SIGMA_Y);
                }
            }
            worst_ep = worst_ep.max((s.plastic_strain - exact.eps_p).abs());
        }
    }
    (worst_s, worst_ep / exact.eps_p.max(1e-300), exact.eps_p)
}

fn run(_ctx: &Ctx) -> Result<Outcome, String> {
    let linear = LinearHardening::new(SIGMA_Y, H).map_err(|e| e.to_string())?;
    let jc = JohnsonCook::new(90e6, 292e6, 0.31).map_err(|e| e.to_string())?;
    // Load 100 steps (ε ≈ 7.7e-3, yield at ≈ 3e-3), unload and yield in reverse for 200.
    let history = [(1.0, 100), (-1.0, 200)];
    let l1 = RATE;
    let l2 = DMat2::from_cols(DVec2::new(RATE, 0.0), DVec2::new(0.0, 0.3 * RATE));
    let l3 = DMat3::from_diagonal(DVec3::new(RATE, -0.6 * RATE, 0.2 * RATE));
    let cases: Vec<(&str, (f64, f64, f64))> = vec![
        ("1D uniaxial strain, linear hardening", drive::<f64, _>(linear, l1, &history)),
        ("2D plane strain, linear hardening", drive::<DVec2, _>(linear, l2, &history)),
        ("3D, linear hardening", drive::<DVec3, _>(linear, l3, &history)),
        ("3D, Johnson–Cook (A = 90 MPa, B = 292 MPa, n = 0.31)", drive::<DVec3, _>(jc, l3, &history)),
    ];
    let mut checks = Vec::new();
    let mut notes = Vec::new();
    for (label, (ds, dep, ep)) in &cases {
        notes.push(format!(
            "{label}: max |S − S_exact|/σ_y = {ds:.2e}, max |ε_p − exact|/ε_p = {dep:.2e}, final ε_p = {ep:.4e}"
        ));
        checks.push(Check::at_most(format!("{label}: deviator error / σ_y"), *ds, 1e-12));
        checks.push(Check::at_most(format!("{label}: plastic strain relative error"), *dep, 1e-12));
        checks.push(Check::at_least(format!("{label}: the path yields (final ε_p)"), *ep, 1e-3));
    }
    notes.push(
        "Proportional loading: the radial return of an elastic trial is the exact J2 solution for any \
         hardening law, so the path must agree to round-off whatever the step; the reverse branch checks \
         elastic unloading and isotropic hardening (reverse yield at σ_y(ε_p))."
            .into(),
    );
    let res = vec![1.0, 2.0, 3.0];
    let errs: Vec<f64> = cases[..3].iter().map(|(_, (ds, _, _))| ds.max(1e-300)).collect();
    Ok(Outcome {
        series: vec![Series::informational("max deviator error / σ_y by dimension (linear hardening)", res, errs)],
        checks,
        notes,
        resolution_label: "dimension".into(),
        error_label: "max |S − S_exact| / σ_y".into(),
    })
}
