//! The registered verification studies.

pub(crate) mod axisym_cylinder_breathing;
pub(crate) mod axisym_hydrostatic;
pub mod axisym_interpolation;
mod axisym_lattice;
pub(crate) mod axisym_noh;
mod axisym_ring_breathing;
mod axisym_ring_kernel;
mod axisym_strain_rates;
pub(crate) mod axisym_taylor_bar;
mod axisym_vs_3d;
pub(crate) mod gradients;
mod interpolation;
mod kernel_moments;
pub(crate) mod lattice_field;
mod noh_wall;
pub mod sedov;
mod single_precision;
pub mod sod;
pub mod solids_elastic_wave;
mod solids_oscillating_plate;
mod solids_plastic_return;
mod solids_rubber_rings;
mod solids_tensile_instability;
mod solids_wall_rebound;
mod taylor_bar_3d;
pub mod taylor_green;
mod walls_accelerating;
mod walls_channel;
pub mod walls_hydrostatic;
mod walls_seed_demo;
mod walls_spin_up;
pub mod walls_tank;

use crate::verify::Study;

/// Every study, in report order.
pub fn all() -> Vec<Study> {
    vec![
        kernel_moments::STUDY,
        interpolation::STUDY,
        gradients::PLAIN,
        gradients::DIFFERENCE,
        gradients::RENORMALISED,
        sod::STUDY,
        noh_wall::STUDY,
        sedov::CARTESIAN,
        taylor_green::STUDY,
        single_precision::STUDY,
        axisym_ring_kernel::STUDY,
        axisym_interpolation::STUDY,
        axisym_strain_rates::STUDY,
        axisym_noh::STUDY,
        sedov::RZ,
        axisym_hydrostatic::STUDY,
        axisym_vs_3d::STUDY,
        walls_seed_demo::STUDY,
        walls_hydrostatic::STUDY,
        walls_accelerating::STUDY,
        walls_channel::COUETTE,
        walls_channel::POISEUILLE,
        walls_spin_up::STUDY,
        solids_plastic_return::STUDY,
        solids_elastic_wave::LONGITUDINAL,
        solids_elastic_wave::SHEAR,
        solids_tensile_instability::STUDY,
        solids_oscillating_plate::STUDY,
        solids_wall_rebound::STUDY,
        solids_rubber_rings::STUDY,
        axisym_cylinder_breathing::STUDY,
        axisym_ring_breathing::STUDY,
        axisym_taylor_bar::STUDY,
    ]
}
