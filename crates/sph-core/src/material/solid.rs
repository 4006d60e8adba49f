//! The hypo-elastic, J2-plastic solid of Libersky & Petschek (1991) and Gray, Monaghan &
//! Swift (2001) in Cartesian 1D (uniaxial strain), 2D (plane strain) and 3D.
//!
//! Docs page `solids.md` §3–§5.

use super::plasticity::{FlowStress, NoYield, radial_return};
use super::{Material, ParticleAt, State, mirror_tensor};
use crate::error::{Result, positive};
use crate::vector::{Matrix, Vector};

/// The state of a solid particle: the deviatoric stress `S` (its in-plane block; the
/// out-of-plane diagonal of 1D and 2D follows from `tr S = 0` in 3D, [`SolidState::out_of_plane`])
/// and the effective plastic strain `ε_p`.
///
/// Derivation: [docs: solids.md §4](sph-docs:solids.html#4-plane-strain-and-uniaxial-strain).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidState<V: Vector> {
    /// The deviatoric stress (symmetric), in-plane block.
    pub deviator: V::Matrix,
    /// The effective plastic strain $\varepsilon_p = \int \sqrt{2 \dot\varepsilon^p : \dot\varepsilon^p / 3} dt$.
    pub plastic_strain: f64,
}

impl<V: Vector> Default for SolidState<V> {
    fn default() -> Self {
        Self { deviator: V::Matrix::zero(), plastic_strain: 0.0 }
    }
}

/// The independent components of the symmetric in-plane deviator, row by row.
const UPPER: [&[(usize, usize)]; 3] =
    [&[(0, 0)], &[(0, 0), (0, 1), (1, 1)], &[(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]];

const NAMES: [&[&str]; 3] = [
    &["s_xx", "plastic_strain"],
    &["s_xx", "s_xy", "s_yy", "plastic_strain"],
    &["s_xx", "s_xy", "s_xz", "s_yy", "s_yz", "s_zz", "plastic_strain"],
];

impl<V: Vector> SolidState<V> {
    /// Each out-of-plane diagonal component of the 3D deviator, $-\operatorname{tr} S/(3 - d)$
    /// (the strain is zero out of plane, so they are equal and keep `tr S = 0`); 0 in 3D.
    pub fn out_of_plane(&self) -> f64 {
        if V::DIM == 3 { 0.0 } else { -self.deviator.trace() / (3 - V::DIM) as f64 }
    }
    /// `S:S` of the 3D deviator, out-of-plane components included.
    pub fn deviator_norm2(&self) -> f64 {
        let zz = self.out_of_plane();
        self.deviator.ddot(&self.deviator) + (3 - V::DIM) as f64 * zz * zz
    }
    /// The von Mises equivalent stress $q = \sqrt{3 S:S/2}$, out-of-plane components included.
    pub fn equivalent_stress(&self) -> f64 {
        (1.5 * self.deviator_norm2()).sqrt()
    }
}

impl<V: Vector> State<V> for SolidState<V> {
    const FIELDS: &'static [&'static str] = NAMES[V::DIM - 1];
    #[inline]
    fn component(&self, k: usize) -> f64 {
        match UPPER[V::DIM - 1].get(k) {
            Some(&(r, c)) => self.deviator.get(r, c),
            None => self.plastic_strain,
        }
    }
    fn from_components(c: &[f64]) -> Self {
        let upper = UPPER[V::DIM - 1];
        let entry = |r: usize, col: usize| {
            let k = upper.iter().position(|&u| u == (r.min(col), r.max(col)));
            k.and_then(|k| c.get(k)).copied().unwrap_or(0.0)
        };
        Self { deviator: V::Matrix::from_fn(entry), plastic_strain: c.get(upper.len()).copied().unwrap_or(0.0) }
    }
    #[inline]
    fn advance(&self, rate: &Self, dt: f64) -> Self {
        Self {
            deviator: self.deviator + rate.deviator * dt,
            plastic_strain: self.plastic_strain + rate.plastic_strain * dt,
        }
    }
    #[inline]
    fn mirror(&self, q: &V::Matrix) -> Self {
        Self { deviator: mirror_tensor::<V>(&self.deviator, q), plastic_strain: self.plastic_strain }
    }
}

/// `a b`, the matrix product.
#[inline]
fn product<V: Vector>(a: &V::Matrix, b: &V::Matrix) -> V::Matrix {
    V::Matrix::from_fn(|r, c| (0..V::DIM).map(|k| a.get(r, k) * b.get(k, c)).sum())
}

/// The Jaumann rate of a hypo-elastic solid: with $L_{ab} = \partial v_a/\partial x_b$,
/// $\dot\varepsilon = (L + L^\mathsf{T})/2$ and the spin $W = (L - L^\mathsf{T})/2$,
///
/// $$\frac{dS}{dt} = 2G\left(\dot\varepsilon - \tfrac13 \operatorname{tr}\dot\varepsilon I\right) + W S - S W,$$
///
/// so that a rigid rotation carries `S` with the body ($S = R S_0 R^\mathsf{T}$). Gray et al.'s
/// $S\Omega - \Omega S$ is the same with their $\Omega = -W$. The trace is the 3D one: the
/// in-plane block's plus `hoop`, the out-of-plane strain rate ($\dot\varepsilon_{\theta\theta}$
/// in r–z, §10; 0 in Cartesian plane strain). The spin of r–z, the hoop vorticity
/// $\Omega^\theta = W_{rz}$, rotates the meridional block and leaves $S_{\theta\theta}$ alone.
///
/// Derivation: [docs: solids.md §3](sph-docs:solids.html#3-hypo-elastic-stress-the-jaumann-rate).
#[inline]
pub fn jaumann_rate<V: Vector>(
    shear_modulus: f64,
    velocity_gradient: &V::Matrix,
    hoop: f64,
    s: &V::Matrix,
) -> V::Matrix {
    let l = *velocity_gradient;
    let lt = l.transpose();
    let (d, w) = ((l + lt) * 0.5, (l - lt) * 0.5);
    let dev = d - V::Matrix::identity() * ((d.trace() + hoop) / 3.0);
    dev * (2.0 * shear_modulus) + product::<V>(&w, s) - product::<V>(s, &w)
}

/// A hypo-elastic solid of shear modulus `G` with the J2 flow stress `Y`:
/// $\sigma = -P I + S$, `P` from the scene's equation of state (a [`crate::eos::SolidEos`]
/// for the longitudinal wave speed in the time step), `S` integrated with the Jaumann rate
/// ([`jaumann_rate`]) and returned to the yield surface after every update
/// ([`radial_return`]). `ElasticPlastic<NoYield>` ([`Elastic`]) never yields.
///
/// Derivation: [docs: solids.md §3](sph-docs:solids.html#3-hypo-elastic-stress-the-jaumann-rate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticPlastic<Y = NoYield> {
    shear_modulus: f64,
    flow: Y,
}

/// A purely elastic solid.
///
/// Derivation: [docs: solids.md §3](sph-docs:solids.html#3-hypo-elastic-stress-the-jaumann-rate).
pub type Elastic = ElasticPlastic<NoYield>;

impl<Y: FlowStress> ElasticPlastic<Y> {
    /// Validated: `G > 0`.
    pub fn new(shear_modulus: f64, flow: Y) -> Result<Self> {
        Ok(Self { shear_modulus: positive("shear_modulus", shear_modulus)?, flow })
    }
    /// The shear modulus G.
    pub fn shear_modulus(&self) -> f64 {
        self.shear_modulus
    }
    /// The flow stress.
    pub fn flow(&self) -> &Y {
        &self.flow
    }
}

impl<V: Vector, Y: FlowStress> Material<V> for ElasticPlastic<Y> {
    type State = SolidState<V>;
    const NEEDS_VELOCITY_GRADIENT: bool = true;
    // The plain gradient: with `StressDivergence` the stress's power and the kinetic energy
    // balance pair by pair (the renormalised one breaks the balance at free surfaces, and a
    // cantilever's energy grows until it tears: docs solids.md §3).
    const RENORMALISED_VELOCITY_GRADIENT: bool = false;

    #[inline]
    fn evaluate(&self, at: &ParticleAt<'_, V, SolidState<V>>) -> (V::Matrix, SolidState<V>) {
        let s = at.state.deviator;
        let rate = jaumann_rate::<V>(self.shear_modulus, &at.velocity_gradient, at.out_of_plane_strain_rate, &s);
        (V::Matrix::identity() * (-at.p) + s, SolidState { deviator: rate, plastic_strain: 0.0 })
    }

    #[inline]
    fn constrain(&self, state: &mut SolidState<V>) {
        if !Y::YIELDS {
            return;
        }
        let q = state.equivalent_stress();
        let (scale, dl) = radial_return(&self.flow, self.shear_modulus, q, state.plastic_strain);
        if dl > 0.0 {
            state.deviator = state.deviator * scale;
            state.plastic_strain += dl;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::plasticity::LinearHardening;
    use glam::{DMat2, DMat3, DVec2, DVec3};

    #[test]
    fn a_state_is_built_back_from_its_components() {
        fn round_trip<V: Vector>(s: SolidState<V>) {
            let c: Vec<f64> = (0..<SolidState<V> as State<V>>::FIELDS.len()).map(|k| s.component(k)).collect();
            assert_eq!(<SolidState<V> as State<V>>::from_components(&c), s);
        }
        round_trip::<f64>(SolidState { deviator: 2.5, plastic_strain: 0.125 });
        let d2 = DMat2::from_cols(DVec2::new(1.0, -0.25), DVec2::new(-0.25, 3.0));
        round_trip::<DVec2>(SolidState { deviator: d2, plastic_strain: 0.5 });
        let d3 = DMat3::from_cols(DVec3::new(1.0, 2.0, 3.0), DVec3::new(2.0, -4.0, 5.0), DVec3::new(3.0, 5.0, 3.0));
        round_trip::<DVec3>(SolidState { deviator: d3, plastic_strain: 1.0 });
    }

    #[test]
    fn a_rigid_rotation_carries_the_deviator_with_the_body() {
        // v = ω × x: L = [[0, −ω], [ω, 0]]; S(t) = R(ωt) S0 R(ωt)ᵀ. Midpoint steps: error O(dt²).
        let omega = 2.0;
        let l = DMat2::from_cols(DVec2::new(0.0, omega), DVec2::new(-omega, 0.0));
        let s0 = DMat2::from_cols(DVec2::new(3.0, 1.0), DVec2::new(1.0, -3.0));
        let error = |steps: usize| {
            let dt = 1.0 / steps as f64;
            let mut s = s0;
            for _ in 0..steps {
                let half = s + jaumann_rate::<DVec2>(1.0, &l, 0.0, &s) * (0.5 * dt);
                s += jaumann_rate::<DVec2>(1.0, &l, 0.0, &half) * dt;
            }
            let r = DMat2::from_angle(omega);
            let exact = r * s0 * r.transpose();
            (s - exact).to_cols_array().iter().map(|e| e.abs()).fold(0.0, f64::max)
        };
        let (e1, e2) = (error(100), error(200));
        assert!(e1 < 1e-2, "{e1}");
        assert!((e1 / e2).log2() > 1.9, "order {}", (e1 / e2).log2());
    }

    #[test]
    fn plane_strain_is_the_3d_solid_with_no_out_of_plane_motion() {
        let flow = LinearHardening::new(1.0, 0.5).unwrap();
        let m = ElasticPlastic::new(10.0, flow).unwrap();
        let l2 = DMat2::from_cols(DVec2::new(0.3, 0.1), DVec2::new(-0.2, -0.05));
        let l3 = DMat3::from_cols(DVec3::new(0.3, 0.1, 0.0), DVec3::new(-0.2, -0.05, 0.0), DVec3::ZERO);
        let (mut s2, mut s3) = (SolidState::<DVec2>::default(), SolidState::<DVec3>::default());
        for _ in 0..200 {
            let r2 = SolidState { deviator: jaumann_rate::<DVec2>(10.0, &l2, 0.0, &s2.deviator), plastic_strain: 0.0 };
            let r3 = SolidState { deviator: jaumann_rate::<DVec3>(10.0, &l3, 0.0, &s3.deviator), plastic_strain: 0.0 };
            s2 = State::<DVec2>::advance(&s2, &r2, 0.01);
            s3 = State::<DVec3>::advance(&s3, &r3, 0.01);
            Material::<DVec2>::constrain(&m, &mut s2);
            Material::<DVec3>::constrain(&m, &mut s3);
        }
        assert!(s2.plastic_strain > 0.1, "the path yields: {}", s2.plastic_strain);
        assert!((s2.plastic_strain - s3.plastic_strain).abs() < 1e-12);
        assert!((s2.out_of_plane() - s3.deviator.z_axis.z).abs() < 1e-12);
        assert!((s2.equivalent_stress() - s3.equivalent_stress()).abs() < 1e-12);
        assert!((s3.equivalent_stress() - flow.flow_stress(s3.plastic_strain)).abs() < 1e-12);
        for (r, c) in [(0, 0), (0, 1), (1, 1)] {
            assert!((s2.deviator.col(c)[r] - s3.deviator.col(c)[r]).abs() < 1e-12);
        }
    }

    #[test]
    fn the_state_names_its_fields_by_dimension() {
        assert_eq!(<SolidState<f64> as State<f64>>::FIELDS, ["s_xx", "plastic_strain"]);
        let s = SolidState::<DVec2> {
            deviator: DMat2::from_cols(DVec2::new(1.0, 2.0), DVec2::new(2.0, 3.0)),
            plastic_strain: 4.0,
        };
        let c: Vec<f64> = (0..4).map(|k| State::<DVec2>::component(&s, k)).collect();
        assert_eq!(c, [1.0, 2.0, 3.0, 4.0]);
        assert!(ElasticPlastic::new(0.0, NoYield).unwrap_err().to_string().contains("`shear_modulus` = 0"));
    }
}
