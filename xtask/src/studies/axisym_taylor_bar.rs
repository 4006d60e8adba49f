//! `axisym/taylor-bar`: the copper Taylor bar in r–z (Kamoulakos's benchmark): a bar at
//! 227 m/s onto a rigid frictionless wall, elastic–plastic with linear hardening, to 80 µs.

use crate::verify::{Check, Ctx, Outcome, Series, Study};
use glam::DVec2;
use sph_axisym::{
    RingContinuity, RingKernel, RingLattice, RingMonaghanViscosity, RingStressDivergence, RingWalls, axis_domain,
    ring_particles,
};
use sph_core::eos::{ElasticModuli, LinearEos, SolidEos};
use sph_core::material::{ElasticPlastic, LinearHardening};
use sph_core::{Solver, SolverConfig, TimeStepControl};
use sph_walls::{GhostDensity, Motion, Segment, Slip, WallBody, Walls};
use std::time::Instant;

pub const STUDY: Study = Study {
    id: "axisym/taylor-bar",
    description: "The copper Taylor bar (L0 = 32.4 mm, R0 = 3.2 mm, 227 m/s onto a rigid frictionless wall; ρ = 8930 kg/m³, E = 117 GPa, ν = 0.35, σ_y = 400 MPa, linear hardening with tangent modulus 100 MPa; 80 µs) in r–z: ElasticPlastic<LinearHardening> on the ring strain rates, linear SolidEos, ring continuity + RingStressDivergence + ring Monaghan viscosity α = 1, β = 2, the wall a sph-walls floor through RingWalls (free-slip, mirror density, the ghosts carrying the mirrored deviator), ring kernel h = 1.2Δ. The final length, the foot radius and the largest effective plastic strain at three resolutions, their convergence, and the r–z run against the published finite-element results (docs solids.md §10).",
    full_only: false,
    run,
};

/// The bar and its material (SI units).
pub(crate) struct TaylorBar {
    pub length: f64,
    pub radius: f64,
    pub speed: f64,
    pub rho0: f64,
    pub young: f64,
    pub poisson: f64,
    pub yield_stress: f64,
    /// The tangent modulus of the bilinear stress–strain curve, `E_t`.
    pub tangent_modulus: f64,
    pub t_end: f64,
}

/// Kamoulakos's copper bar.
pub(crate) const COPPER: TaylorBar = TaylorBar {
    length: 32.4e-3,
    radius: 3.2e-3,
    speed: 227.0,
    rho0: 8930.0,
    young: 117e9,
    poisson: 0.35,
    yield_stress: 400e6,
    tangent_modulus: 100e6,
    t_end: 80e-6,
};

const ETA: f64 = 1.2;

impl TaylorBar {
    /// The plastic hardening modulus of the bilinear curve, `H = E E_t/(E − E_t)` (the slope
    /// of the flow stress against the plastic strain; `E_t` is against the total strain).
    pub fn hardening_modulus(&self) -> f64 {
        self.young * self.tangent_modulus / (self.young - self.tangent_modulus)
    }
}

/// What a run gives.
pub(crate) struct BarResult {
    pub length: f64,
    pub foot_radius: f64,
    pub max_plastic_strain: f64,
    pub rings: usize,
    pub steps: u64,
    pub wall_s: f64,
    /// The bar's profile at the end: (height, outer radius) by layer of initial spacing.
    pub profile: Vec<(f64, f64)>,
    /// Kinetic energy at the end over the initial.
    pub kinetic_left: f64,
}

/// The bar's final length and foot radius from its particles' `(height, distance from the
/// axis)`: the highest particle plus `Δ/2`, and the outermost within `Δ` of the wall plus `Δ/2`
/// (a particle stands for a cell of the initial spacing). Shared by the r–z and the 3D runs.
pub(crate) fn bar_shape(points: impl Iterator<Item = (f64, f64)> + Clone, dx: f64) -> (f64, f64) {
    let top = points.clone().map(|(z, _)| z).fold(f64::MIN, f64::max);
    let foot = points.filter(|&(z, _)| z < dx).map(|(_, r)| r).fold(0.0, f64::max);
    (top + 0.5 * dx, foot + 0.5 * dx)
}

/// The bar in r–z with `n` rings across its radius.
pub(crate) fn run_rz(bar: &TaylorBar, n: usize) -> Result<BarResult, String> {
    let e = |e: sph_core::SphError| e.to_string();
    let ea = |e: sph_axisym::AxisymError| e.to_string();
    let ew = |e: sph_walls::WallError| e.to_string();
    let dx = bar.radius / n as f64;
    let nz = (bar.length / dx).round();
    let lattice = RingLattice { r_max: bar.radius, z_min: 0.0, z_max: nz * dx, dx, eta: ETA, rho0: bar.rho0, u0: 0.0 };
    let mut init = lattice.build().map_err(ea)?;
    for p in &mut init {
        p.v = DVec2::new(0.0, -bar.speed);
    }
    let rings = init.len();
    let moduli = ElasticModuli::from_young_poisson(bar.young, bar.poisson).map_err(e)?;
    let eos = SolidEos::<LinearEos>::linear(bar.rho0, moduli).map_err(e)?;
    let flow = LinearHardening::new(bar.yield_stress, bar.hardening_modulus()).map_err(e)?;
    let material = ElasticPlastic::new(moduli.shear, flow).map_err(e)?;
    let terms =
        (RingContinuity, RingStressDivergence::<false>, RingMonaghanViscosity::<false>::new(1.0, 2.0).map_err(e)?);
    // The wall: z = 0 from the axis out past any foot the bar can spread to.
    let floor = Segment::new("wall", DVec2::ZERO, DVec2::new(6.0 * bar.radius, 0.0), DVec2::Y).map_err(ew)?;
    let walls = Walls::new(sph_axisym::KAPPA, DVec2::ZERO, GhostDensity::Mirror)
        .map_err(ew)?
        .with_body(WallBody::new("wall", Motion::fixed(), Slip::FreeSlip).with_wall(floor));
    let walls = RingWalls::new(walls).map_err(ea)?;
    let config =
        SolverConfig::<DVec2> { domain: axis_domain(), timestep: TimeStepControl::default(), ..Default::default() };
    let particles = ring_particles(&init).map_err(ea)?;
    let mut s: Solver<DVec2, RingKernel, _, _, _, _> =
        Solver::with_material(particles, config, eos, terms, walls, material).map_err(e)?;
    let kinetic0 = s.particles().fluid_kinetic_energy();
    let t0 = Instant::now();
    while s.step_towards(bar.t_end).map_err(e)?.is_some() {}
    let wall_s = t0.elapsed().as_secs_f64();
    let p = s.particles();
    let nf = p.n_fluid();
    let (length, foot_radius) = bar_shape((0..nf).map(|k| (p.x[k].y, p.x[k].x)), dx);
    let top = length - 0.5 * dx;
    let max_plastic_strain = s.state().iter().map(|st| st.plastic_strain).fold(0.0, f64::max);
    // The outer radius of every layer of initial spacing in height.
    let layers = ((top / dx).ceil() as usize).max(1);
    let mut profile: Vec<(f64, f64)> = (0..layers).map(|l| ((l as f64 + 0.5) * dx, 0.0)).collect();
    for k in 0..nf {
        let l = ((p.x[k].y / dx).floor().max(0.0) as usize).min(layers - 1);
        profile[l].1 = profile[l].1.max(p.x[k].x + 0.5 * dx);
    }
    Ok(BarResult {
        length,
        foot_radius,
        max_plastic_strain,
        rings,
        steps: s.step_count(),
        wall_s,
        profile,
        kinetic_left: p.fluid_kinetic_energy() / kinetic0,
    })
}

fn run(ctx: &Ctx) -> Result<Outcome, String> {
    let bar = COPPER;
    let ns: Vec<usize> = if ctx.full { vec![6, 8, 12, 16, 24] } else { vec![6, 8, 12] };
    let mut notes = Vec::new();
    let (mut lengths, mut feet, mut strains) = (Vec::new(), Vec::new(), Vec::new());
    let (mut coarsest, mut finest_profile) = (None, None);
    for &n in &ns {
        let r = run_rz(&bar, n)?;
        notes.push(format!(
            "n = {n} rings across R0 ({} rings): final length {:.3} mm, foot radius {:.3} mm, max ε_p {:.3}, kinetic energy left {:.2e}, {} steps, {:.1} s",
            r.rings,
            r.length * 1e3,
            r.foot_radius * 1e3,
            r.max_plastic_strain,
            r.kinetic_left,
            r.steps,
            r.wall_s
        ));
        lengths.push(r.length * 1e3);
        feet.push(r.foot_radius * 1e3);
        strains.push(r.max_plastic_strain);
        finest_profile = Some(r.profile.clone());
        coarsest.get_or_insert(r);
    }
    let res: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    // The 3D quarter bar at the coarsest resolution, beside the r–z run there.
    let n3 = ns[0];
    let rz = coarsest.ok_or("no resolution")?;
    let d3 = super::taylor_bar_3d::run_3d(&bar, n3)?;
    notes.push(format!(
        "3D quarter bar, {n3} particles across R0 ({} particles, Wendland C2 h = 1.5Δ): final length {:.3} mm, foot radius {:.3} mm, max ε_p {:.3}, {} steps, {:.1} s; the r–z run at the same Δ: {:.3} mm, {:.3} mm, {:.3}, {:.1} s: r–z is {:.1}× faster",
        d3.rings,
        d3.length * 1e3,
        d3.foot_radius * 1e3,
        d3.max_plastic_strain,
        d3.steps,
        d3.wall_s,
        rz.length * 1e3,
        rz.foot_radius * 1e3,
        rz.max_plastic_strain,
        rz.wall_s,
        d3.wall_s / rz.wall_s
    ));
    // Successive differences: the convergence of each quantity without a reference.
    let diffs = |v: &[f64]| v.windows(2).map(|w| (w[1] - w[0]).abs()).collect::<Vec<f64>>();
    let finest_length = *lengths.last().unwrap_or(&f64::NAN);
    let finest_foot = *feet.last().unwrap_or(&f64::NAN);
    let last_change = diffs(&lengths).last().copied().unwrap_or(f64::NAN) / finest_length;
    // The r–z discretisation error, estimated by the spread between the coarsest and the
    // finest run, bounds the 3D–r–z difference at the coarsest Δ.
    let spread = |v: &[f64]| (v[0] - v[v.len() - 1]).abs();
    let checks = vec![
        Check::at_least("final length (mm), finest", finest_length, 20.5),
        Check::at_most("final length (mm), finest", finest_length, 22.5),
        Check::at_least("foot radius (mm), finest", finest_foot, 6.0),
        Check::at_most("foot radius (mm), finest", finest_foot, 8.0),
        Check::at_most("relative change of the final length, last refinement", last_change, 0.02),
        Check::at_most(
            "|L_3D − L_rz| at the coarsest Δ over the r–z spread",
            (d3.length * 1e3 - lengths[0]).abs() / spread(&lengths),
            1.0,
        ),
        Check::at_most(
            "|R_3D − R_rz| at the coarsest Δ over the r–z spread",
            (d3.foot_radius * 1e3 - feet[0]).abs() / spread(&feet),
            1.0,
        ),
    ];
    if let Some(profile) = &finest_profile {
        let step = (profile.len() / 10).max(1);
        let points: Vec<String> =
            profile.iter().step_by(step).map(|(z, r)| format!("{:.2}: {:.2}", z * 1e3, r * 1e3)).collect();
        notes.push(format!("profile at the finest resolution, height: outer radius (mm): {}", points.join(", ")));
    }
    let res_d: Vec<f64> = res[1..].to_vec();
    Ok(Outcome {
        series: vec![
            Series::informational("|ΔL_f| between successive resolutions (mm)", res_d.clone(), diffs(&lengths)),
            Series::informational("|ΔR_foot| between successive resolutions (mm)", res_d.clone(), diffs(&feet)),
            Series::informational("|Δε_p,max| between successive resolutions", res_d, diffs(&strains)),
        ],
        checks,
        notes,
        resolution_label: "rings across R0".into(),
        error_label: "change from the next coarser run".into(),
    })
}
