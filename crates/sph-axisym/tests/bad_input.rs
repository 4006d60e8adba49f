//! Bad input gives an error that names the field and the value.

use glam::DVec2;
use sph_axisym::{AxisymError, RingLattice, RingPair, axis_domain_periodic_z, ring_particles};
use sph_core::ParticleInit;

fn ring(r: f64, h: f64) -> ParticleInit<DVec2> {
    ParticleInit { x: DVec2::new(r, 0.0), v: DVec2::ZERO, m: 1.0, rho: 1.0, h, u: 0.0 }
}

#[test]
fn a_negative_radius_at_set_up_is_named() {
    let err = ring_particles(&[ring(0.1, 0.1), ring(-0.25, 0.1)]).unwrap_err();
    assert_eq!(err, AxisymError::NegativeRadius { index: 1, value: -0.25 });
    let msg = err.to_string();
    assert!(msg.contains("`r` = -0.25") && msg.contains("ring 1"), "{msg}");
    assert!(ring_particles(&[ring(f64::NAN, 0.1)]).is_err());
}

#[test]
fn a_non_positive_smoothing_length_is_named() {
    for h in [0.0, -1.0, f64::INFINITY] {
        let msg = ring_particles(&[ring(0.1, h)]).unwrap_err().to_string();
        assert!(msg.contains(&format!("`h` = {h}")), "{msg}");
        let msg = RingPair::checked(0.1, 0.2, 0.0, h).unwrap_err().to_string();
        assert!(msg.contains(&format!("`h` = {h}")), "{msg}");
    }
    assert!(RingPair::checked(-0.1, 0.2, 0.0, 0.1).unwrap_err().to_string().contains("`r` = -0.1"));
    assert!(RingPair::checked(0.1, 0.2, f64::NAN, 0.1).unwrap_err().to_string().contains("`dz`"));
    assert!(RingPair::checked(0.0, 0.2, 0.1, 0.1).is_ok());
}

#[test]
fn core_errors_pass_through_with_their_field() {
    let mut p = ring(0.1, 0.1);
    p.m = -2.0;
    let msg = ring_particles(&[p]).unwrap_err().to_string();
    assert!(msg.contains("`m` = -2"), "{msg}");
    let msg = axis_domain_periodic_z(1.0, 0.0).unwrap_err().to_string();
    assert!(msg.contains("periodic box"), "{msg}");
}

#[test]
fn lattice_parameters_are_checked() {
    let good = RingLattice { r_max: 1.0, z_min: 0.0, z_max: 1.0, dx: 0.1, eta: 1.2, rho0: 1.0, u0: 0.0 };
    assert_eq!(good.build().unwrap().len(), 100);
    let msg = RingLattice { dx: 0.0, ..good }.build().unwrap_err().to_string();
    assert!(msg.contains("`dx` = 0"), "{msg}");
    let msg = RingLattice { r_max: 1.05, ..good }.build().unwrap_err().to_string();
    assert!(msg.contains("`r_max` = 1.05"), "{msg}");
    let msg = RingLattice { eta: -1.0, ..good }.build().unwrap_err().to_string();
    assert!(msg.contains("`eta` = -1"), "{msg}");
}
