//! Gas scenes (`[gas]` instead of `[liquid]`): the ideal gas with its energy equation, for
//! shocks and blasts as the shock studies run them (`core/sedov`, `axisym/sedov`,
//! `axisym/noh`; docs pages `scene-files.md` §9 and `shocks.md`): summation density, the
//! σ = 2 pressure gradient with its compression work, Monaghan's viscosity with its heating,
//! Price's artificial conductivity where the file asks; in r–z the ring forms of sph-axisym.
//!
//! The kernel (cubic spline or Wendland C2 in 1D, 2D and 3D, the ring kernel in r–z), the
//! viscosity (Monaghan's, or with Morris & Monaghan's switch in 1D, 2D and 3D) and the
//! conductivity are types: 3 × 2 × 2 × 2 + 2 = 26 instantiations. The smoothing length that
//! follows the density is either applied by the run between steps ([`SmoothingRule`]), as the
//! Sedov and Noh studies' driver applies it, or made consistent with the density inside the
//! solver's evaluation (`adaptive_h.consistent`, as `core/sod` runs the switch).

use crate::build::{Built, WallDim, build};
use crate::dispatch::{Job, Medium, Parts, SceneWalls};
use crate::load::{Scene, SceneError};
use crate::snapshot_fields::StateArrays;
use crate::spec::{AdaptiveHSpec, DiffusionModel, Dimension, GasSpec, KernelName, SceneFile, SwitchSpec};
use crate::validate::{At, Invalid};
use sph_axisym::{RingArtificialConductivity, RingKernel, RingMonaghanViscosity, RingPressure};
use sph_core::eos::IdealGas;
use sph_core::glam::{DVec2, DVec3};
use sph_core::kernel::{CubicSpline, Kernel, WendlandC2};
use sph_core::material::{Inviscid, Material, MorrisMonaghanSwitch};
use sph_core::terms::{ArtificialConductivity, MonaghanViscosity, PairTerm, Pressure, SigmaTwo, SwitchedViscosity};
use sph_core::{HealthLimits, NoGhosts, Particles, SmoothingLength, Solver, Vector};
use sph_walls::{WallBody, Walls};

/// The terms of a Cartesian gas scene: the σ = 2 pressure gradient with the compression
/// work `du/dt`, the artificial viscosity `A` with its heating (Monaghan's, or switched), and
/// the conductivity `C` (`()` where the file asks for none).
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub type GasTerms<A, C> = (Pressure<SigmaTwo, true>, A, C);

/// The terms of an r–z gas scene: their ring forms.
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub type RzGasTerms<C> = (RingPressure<true>, RingMonaghanViscosity<true>, C);

/// A Cartesian gas scene's solver: its walls (mirror ghosts that carry the gas's density,
/// energy and, for the switch, α across the wall; none where the file has no `[[wall]]`), its
/// material the viscosity's (the switch's per-particle α, or none).
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub type GasSolver<V, K, A, C> = Solver<V, K, IdealGas, GasTerms<A, C>, Walls<V>, <A as FromGasViscosity<V>>::Material>;

/// A Cartesian gas scene's solver and its other parts.
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub type GasParts<V, K, A, C> = (GasSolver<V, K, A, C>, Parts);

/// An r–z gas scene's solver (the axis is the domain's mirror, as for every r–z scene).
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub type RzGasSolver<C> = Solver<DVec2, RingKernel, IdealGas, RzGasTerms<C>, NoGhosts>;

impl<V: Vector> SceneWalls<V> for NoGhosts {
    fn bodies(&self) -> &[WallBody<V>] {
        &[]
    }
}

/// How a gas scene's smoothing lengths follow the density after every step
/// (`scheme.adaptive_h` without `consistent`): `h = η (m/ρ)^(1/d)` in 1D, 2D and 3D,
/// `h = η √(m/(2π r ρ))` for a
/// ring (r floored at `10⁻³ dx`), with `η = h/dx`, kept within `[min, max]`.
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothingRule {
    /// η = h/dx.
    pub eta: f64,
    /// The smallest h (absolute).
    pub min: f64,
    /// The largest h (absolute).
    pub max: f64,
    /// The ring's form, with its floor on r; `None` for the Cartesian form.
    pub ring_floor: Option<f64>,
}

impl SmoothingRule {
    /// The file's rule, if it asks for one applied between steps (a consistent h is the
    /// solver's: [`SmoothingLength::Consistent`]).
    pub fn of(s: &SceneFile) -> Option<Self> {
        let a = s.scheme.adaptive_h.filter(|a| !a.consistent)?;
        let h0 = s.scheme.h_over_dx * s.scheme.dx;
        let ring = s.scene.dimension == Dimension::Rz;
        Some(Self {
            eta: s.scheme.h_over_dx,
            min: a.min() * h0,
            max: a.max() * h0,
            ring_floor: ring.then_some(1e-3 * s.scheme.dx),
        })
    }

    /// The smoothing length of a particle of mass `m` and density `rho` at `x`.
    #[inline]
    pub fn h<V: Vector>(&self, m: f64, rho: f64, x: V) -> f64 {
        let h = match (self.ring_floor, V::DIM) {
            (Some(floor), _) => sph_axisym::setup::ring_smoothing_length(m, rho, x.get(0), self.eta, floor),
            (None, 3) => self.eta * (m / rho).cbrt(),
            (None, 2) => self.eta * (m / rho).sqrt(),
            (None, _) => self.eta * (m / rho),
        };
        // Not `clamp`: a NaN density must reach the health check, not a panic.
        h.max(self.min).min(self.max)
    }

    /// Sets the fluid's smoothing lengths from their densities.
    pub fn apply<V: Vector>(&self, p: &mut Particles<V>) {
        for k in 0..p.n_fluid() {
            p.h[k] = self.h(p.m[k], p.rho[k], p.x[k]);
        }
    }
}

fn at_gas() -> At {
    At::root().key("gas")
}

/// `scheme.adaptive_h`: bounds for the lagged rule, a tolerance for the consistent one.
fn adaptive_h(s: &SceneFile, a: &AdaptiveHSpec) -> Result<(), Invalid> {
    let at = At::root().key("scheme").key("adaptive_h");
    if a.consistent {
        if s.scene.dimension == Dimension::Rz {
            return at.key("consistent").fail(
                "the ring's smoothing length is not iterated yet: an r–z scene sets it from the last step (leave `consistent` out)",
            );
        }
        for (key, given) in [("min", a.min.is_some()), ("max", a.max.is_some())] {
            if given {
                return at.key(key).fail(
                    "a consistent smoothing length has no bounds (it is the density's own, and the cell list follows the largest): leave `min` and `max` out",
                );
            }
        }
        if let Some(t) = a.tolerance
            && !(t > 0.0 && t < 1.0)
        {
            return at.key("tolerance").fail(format!("{t}: give a relative change in (0, 1), such as 1e-3"));
        }
        return Ok(());
    }
    if a.tolerance.is_some() {
        return at
            .key("tolerance")
            .fail("the tolerance is the consistent iteration's: give `consistent = true`, or leave it out");
    }
    let (min, max) = (a.min(), a.max());
    at.key("min").non_negative(min)?;
    at.key("max").positive(max)?;
    if min > max {
        return at.key("min").fail(format!("{min} lies above `max` = {max}"));
    }
    if max > 4.0 {
        return at.key("max").fail(format!(
            "{max}: the smoothing length may grow at most 4 times (the cell list's cells follow the largest h, and each pair pass grows with its square)"
        ));
    }
    Ok(())
}

/// `scheme.viscosity.switch`: Cartesian only, below the viscosity's α, and never with
/// smoothing lengths that lag the density.
fn switch(s: &SceneFile, sw: &SwitchSpec) -> Result<(), Invalid> {
    let at = At::root().key("scheme").key("viscosity").key("switch");
    if s.scene.dimension == Dimension::Rz {
        return at.fail("the ring viscosity has no switch yet: an r–z gas scene runs with a fixed `alpha`");
    }
    let alpha = s.scheme.viscosity.alpha.unwrap_or(0.0);
    if sw.alpha_min >= alpha {
        return at.key("alpha_min").fail(format!(
            "{} lies at or above the viscosity's `alpha` = {alpha}, the switch's largest α",
            sw.alpha_min
        ));
    }
    MorrisMonaghanSwitch::new(sw.alpha_min, alpha, sw.decay).or_else(|e| at.fail(e.to_string()))?;
    if s.scheme.adaptive_h.is_some_and(|a| !a.consistent) {
        return At::root().key("scheme").key("adaptive_h").fail(
            "with the viscosity switch, smoothing lengths set from the last step's densities drive a grid-scale instability where α is small (docs shocks.md §5): give `consistent = true`",
        );
    }
    Ok(())
}

/// The checks a gas scene needs: the gas's values, and what it cannot have yet refused by
/// name (walls in r–z, density diffusion, shifting, laminar viscosity, the wall guard force,
/// hydrostatic blocks; kernels other than the verified ones).
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub fn validate(s: &SceneFile, gas: &GasSpec) -> Result<(), Invalid> {
    let at = at_gas();
    IdealGas::new(gas.gamma).or_else(|e| at.key("gamma").fail(e.to_string()))?;
    at.key("rho0").positive(gas.rho0)?;
    at.key("pressure").non_negative(gas.pressure)?;
    let dim = s.scene.dimension.axes();
    if let Some(g) = &gas.gravity {
        at.key("gravity").vector(g, dim)?;
    }
    if let Some(b) = &gas.blast {
        at.key("blast").key("centre").vector(&b.centre, dim)?;
        at.key("blast").key("energy").positive(b.energy)?;
        if s.scene.dimension == Dimension::Rz && b.centre[0] != 0.0 {
            return at.key("blast").key("centre").index(0).fail(format!(
                "r = {}: an r–z blast is a point of the axis (r = 0), a spherical blast; off the axis it would be a ring",
                b.centre[0]
            ));
        }
    }
    let scheme = At::root().key("scheme");
    if s.scheme.viscosity.alpha.is_none() {
        return scheme
            .key("viscosity")
            .fail("a gas needs the artificial viscosity for its shocks: give `alpha` (1 is usual, with `beta = 2`)");
    }
    if s.scheme.viscosity.nu.is_some() {
        return scheme.key("viscosity").key("nu").fail("a gas scene has no laminar viscosity yet");
    }
    if let Some(c) = s.scheme.conductivity {
        scheme.key("conductivity").non_negative(c)?;
    }
    if let Some(a) = &s.scheme.adaptive_h {
        adaptive_h(s, a)?;
    }
    if let Some(sw) = &s.scheme.viscosity.switch {
        switch(s, sw)?;
    }
    if s.scene.dimension == Dimension::Rz
        && let Some(k) = s.blocks.iter().position(|b| b.spacing.is_some())
    {
        return At::root()
            .key("block")
            .index(k)
            .key("spacing")
            .fail("an r–z scene's rings lie on one lattice: a block's own spacing is for 1D, 2D and 3D gas scenes");
    }
    let unused = [
        (
            "density_diffusion",
            s.scheme.density_diffusion.model != DiffusionModel::None,
            "δ-SPH diffuses a liquid's density; a gas's density is summed",
        ),
        ("shifting", s.scheme.shifting.is_some(), "shifting moves a liquid's particles; a gas's are its mass"),
        (
            "wall_repulsion",
            s.scheme.wall_repulsion.is_some(),
            "a gas is held off its walls by its ghosts' pressure, with no guard force",
        ),
    ];
    if let Some((key, _, why)) = unused.iter().find(|u| u.1) {
        return scheme.key(key).fail(format!("not for a gas scene: {why}"));
    }
    let kernel = s.scheme.kernel(s.scene.dimension);
    if !matches!(kernel, KernelName::CubicSpline | KernelName::WendlandC2 | KernelName::Ring) {
        return scheme.key("kernel").fail(format!(
            "`{}`: a gas scene runs with `cubic-spline` or `wendland-c2` (the kernels its studies verify; docs shocks.md)",
            kernel.key()
        ));
    }
    if !s.walls.is_empty() && s.scene.dimension == Dimension::Rz {
        return At::root().key("wall").index(0).fail(
            "an r–z gas scene has no walls yet (1D, 2D and 3D gases have): bound it with a `[periodic]` z, or leave its edge free",
        );
    }
    for (k, b) in s.blocks.iter().enumerate() {
        if b.hydrostatic.is_some() {
            return At::root()
                .key("block")
                .index(k)
                .key("hydrostatic")
                .fail("a gas block starts at its `density` and `pressure`: leave `hydrostatic` out");
        }
    }
    Ok(())
}

/// The artificial conductivity a gas scene may ask for (`()`: none).
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub trait FromGas<V: Vector>: PairTerm<V> {
    /// The term from the file.
    fn from_gas(s: &SceneFile) -> Result<Self, Invalid>;
}

impl<V: Vector> FromGas<V> for () {
    fn from_gas(_s: &SceneFile) -> Result<Self, Invalid> {
        Ok(())
    }
}

fn conductivity(s: &SceneFile) -> (f64, At) {
    (s.scheme.conductivity.unwrap_or(0.0), At::root().key("scheme").key("conductivity"))
}

impl<V: Vector> FromGas<V> for ArtificialConductivity {
    fn from_gas(s: &SceneFile) -> Result<Self, Invalid> {
        let (a, at) = conductivity(s);
        ArtificialConductivity::new(a).or_else(|e| at.fail(e.to_string()))
    }
}

impl FromGas<DVec2> for RingArtificialConductivity {
    fn from_gas(s: &SceneFile) -> Result<Self, Invalid> {
        let (a, at) = conductivity(s);
        RingArtificialConductivity::new(a).or_else(|e| at.fail(e.to_string()))
    }
}

/// The artificial viscosity of a Cartesian gas scene with the material that carries what it
/// reads: Monaghan's with the file's fixed (α, β) over an inviscid gas, or the switched one
/// over Morris & Monaghan's switch (each particle's α its state, β = (β/α) α).
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub trait FromGasViscosity<V: Vector>: PairTerm<V> + Sized {
    /// The gas's material.
    type Material: Material<V, State: StateArrays<V>>;
    /// The term and the material from the file.
    fn from_gas(s: &SceneFile) -> Result<(Self, Self::Material), Invalid>;
}

fn at_viscosity() -> At {
    At::root().key("scheme").key("viscosity")
}

impl<V: Vector> FromGasViscosity<V> for MonaghanViscosity<true> {
    type Material = Inviscid;
    fn from_gas(s: &SceneFile) -> Result<(Self, Inviscid), Invalid> {
        let v = &s.scheme.viscosity;
        let av = MonaghanViscosity::new(v.alpha.unwrap_or(0.0), v.beta.unwrap_or(0.0))
            .or_else(|x| at_viscosity().fail(x.to_string()))?;
        Ok((av, Inviscid))
    }
}

impl<V: Vector> FromGasViscosity<V> for SwitchedViscosity<true> {
    type Material = MorrisMonaghanSwitch;
    fn from_gas(s: &SceneFile) -> Result<(Self, MorrisMonaghanSwitch), Invalid> {
        let v = &s.scheme.viscosity;
        let at = at_viscosity().key("switch");
        let Some(sw) = v.switch else { return at.fail("the switched viscosity needs `switch`") };
        let alpha = v.alpha.unwrap_or(0.0);
        let switch = MorrisMonaghanSwitch::new(sw.alpha_min, alpha, sw.decay).or_else(|x| at.fail(x.to_string()))?;
        let av =
            switch.viscosity::<true>(v.beta.unwrap_or(0.0) / alpha).or_else(|x| at_viscosity().fail(x.to_string()))?;
        Ok((av, switch))
    }
}

/// The one dispatch of a gas scene: its dimension, kernel, viscosity and conductivity
/// become the solver's types.
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub fn dispatch<J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    let c = scene.file.scheme.conductivity.is_some();
    match scene.file.scene.dimension {
        Dimension::One => kernel::<f64, J>(scene, job),
        Dimension::Two => kernel::<DVec2, J>(scene, job),
        Dimension::Three => kernel::<DVec3, J>(scene, job),
        Dimension::Rz if c => {
            let (solver, parts) = rz_gas_solver::<RingArtificialConductivity>(scene)?;
            Ok(job.run_medium(scene, solver, parts))
        }
        Dimension::Rz => {
            let (solver, parts) = rz_gas_solver::<()>(scene)?;
            Ok(job.run_medium(scene, solver, parts))
        }
    }
}

fn kernel<V: WallDim, J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    match scene.file.scheme.kernel(scene.file.scene.dimension) {
        KernelName::CubicSpline => switched::<V, CubicSpline, J>(scene, job),
        // The validation refuses every other kernel.
        _ => switched::<V, WendlandC2, J>(scene, job),
    }
}

fn switched<V: WallDim, K: Kernel, J: Job>(scene: &Scene, job: J) -> Result<J::Output, SceneError> {
    if scene.file.scheme.viscosity.switch.is_some() {
        conducting::<V, K, SwitchedViscosity<true>, J>(scene, job)
    } else {
        conducting::<V, K, MonaghanViscosity<true>, J>(scene, job)
    }
}

fn conducting<V: WallDim, K: Kernel, A: FromGasViscosity<V>, J: Job>(
    scene: &Scene,
    job: J,
) -> Result<J::Output, SceneError> {
    if scene.file.scheme.conductivity.is_some() {
        let (solver, parts) = gas_solver::<V, K, A, ArtificialConductivity>(scene)?;
        Ok(job.run_medium(scene, solver, parts))
    } else {
        let (solver, parts) = gas_solver::<V, K, A, ()>(scene)?;
        Ok(job.run_medium(scene, solver, parts))
    }
}

/// The gas's equation of state and the file's (α, β) viscosity for both geometries.
fn eos(scene: &Scene) -> Result<(IdealGas, (f64, f64)), SceneError> {
    let e = |i: Invalid| scene.error(i);
    let missing = || e(Invalid { path: vec![], message: "a gas scene needs a `[gas]` table".into() });
    let gas = scene.file.gas.as_ref().ok_or_else(missing)?;
    let eos = IdealGas::new(gas.gamma).or_else(|x| at_gas().key("gamma").fail(x.to_string())).map_err(e)?;
    let v = &scene.file.scheme.viscosity;
    Ok((eos, (v.alpha.unwrap_or(0.0), v.beta.unwrap_or(0.0))))
}

/// The blast's energy into the particles within `2h` of its centre, in proportion to
/// `m W(r)` of the shape `w`, on top of their own.
fn deposit<V: Vector>(scene: &Scene, p: &mut Particles<V>, w: impl Fn(f64) -> f64) -> Result<(), SceneError> {
    let Some(blast) = scene.file.gas.as_ref().and_then(|g| g.blast.as_ref()) else {
        return Ok(());
    };
    let c = V::from_fn(|a| blast.centre[a]);
    let h = scene.file.scheme.h_over_dx * scene.file.scheme.dx;
    let r = |k: usize| (p.x[k] - c).norm();
    let inside: Vec<usize> = (0..p.n_fluid()).filter(|&k| r(k) < 2.0 * h).collect();
    let total: f64 = inside.iter().map(|&k| p.m[k] * w(r(k))).sum();
    if inside.is_empty() || total.is_nan() || total <= 0.0 {
        return Err(scene.error(Invalid {
            path: at_gas().key("blast").key("centre").0,
            message: format!("{:?}: no particle lies within 2h = {} of the blast's centre", blast.centre, 2.0 * h),
        }));
    }
    let weights: Vec<f64> = inside.iter().map(|&k| w(r(k))).collect();
    for (&k, wk) in inside.iter().zip(weights) {
        p.u[k] += blast.energy * wk / total;
    }
    Ok(())
}

/// A gas scene's health limits: only finite values (its density and speed have no band).
fn finite_only() -> HealthLimits {
    HealthLimits { density_band: None, max_speed: None }
}

fn parts(scene: &Scene, counts: Vec<usize>, kernel: &'static str) -> Parts {
    Parts { counts, outlines: Vec::new(), kernel, medium: Medium::Gas, smoothing: SmoothingRule::of(&scene.file) }
}

/// The Cartesian gas solver of `scene` with the viscosity `A` and the conductivity `C`
/// (public so that a test can compare it with the same scene built in Rust).
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub fn gas_solver<V: WallDim, K: Kernel, A: FromGasViscosity<V>, C: FromGas<V>>(
    scene: &Scene,
) -> Result<GasParts<V, K, A, C>, SceneError> {
    let Built { mut particles, counts, mut config, walls, outlines, .. } = build::<V, K>(scene)?;
    let e = |i: Invalid| scene.error(i);
    let (eos, _) = eos(scene)?;
    let s = &scene.file;
    let h = s.scheme.h_over_dx * s.scheme.dx;
    deposit(scene, &mut particles, |r| K::value::<V, f64>(r, h))?;
    let (av, material) = A::from_gas(s).map_err(e)?;
    let terms = (Pressure::<SigmaTwo, true>(SigmaTwo), av, C::from_gas(s).map_err(e)?);
    config.health = finite_only();
    if let Some(a) = s.scheme.adaptive_h.filter(|a| a.consistent) {
        config.smoothing = SmoothingLength::Consistent { eta: s.scheme.h_over_dx, tolerance: a.tolerance() };
    }
    let solver = Solver::with_material(particles, config, eos, terms, walls, material)
        .map_err(|x| e(Invalid { path: vec![], message: x.to_string() }))?;
    let parts = Parts { outlines, ..parts(scene, counts, <K as Kernel>::NAME) };
    Ok((solver, parts))
}

/// The r–z gas solver of `scene` with the conductivity `C`.
///
/// [docs: scene-files.md §9](sph-docs:scene-files.html#9-gases).
pub fn rz_gas_solver<C: FromGas<DVec2>>(scene: &Scene) -> Result<(RzGasSolver<C>, Parts), SceneError> {
    let Built { mut particles, counts, mut config, .. } = build::<DVec2, RingKernel>(scene)?;
    let e = |i: Invalid| scene.error(i);
    let (eos, (alpha, beta)) = eos(scene)?;
    let h = scene.file.scheme.h_over_dx * scene.file.scheme.dx;
    // The ring kernel is the 3D Gaussian averaged over the ring: the blast's weights are
    // that Gaussian's shape about the centre on the axis.
    deposit(scene, &mut particles, |r| (-(r * r) / (h * h)).exp())?;
    let av = RingMonaghanViscosity::<true>::new(alpha, beta)
        .or_else(|x| At::root().key("scheme").key("viscosity").fail(x.to_string()))
        .map_err(e)?;
    let terms = (RingPressure::<true>, av, C::from_gas(&scene.file).map_err(e)?);
    config.health = finite_only();
    let solver = Solver::new(particles, config, eos, terms, NoGhosts)
        .map_err(|x| e(Invalid { path: vec![], message: x.to_string() }))?;
    Ok((solver, parts(scene, counts, "ring")))
}
