//! The Bessel functions of the ring kernel against the mpmath reference table
//! (`tests/data/bessel_reference.csv`), the slow independent evaluations, and their limits.

mod common;

use common::{reference_rows, rel};
use proptest::prelude::*;
use sph_axisym::bessel::{RingBessel, i0e, ratios, reference, seams};

#[test]
fn every_reference_row_to_1e_14() {
    let rows = reference_rows();
    assert!(rows.len() > 1200);
    let mut worst = [(0.0f64, 0.0f64); 5];
    for [b, e0, r1, s1, q2, q3] in rows {
        let got = ratios(b);
        let errs = [rel(got.i0e, e0), rel(got.r1, r1), rel(got.s1, s1), rel(got.q2, q2), rel(got.q3, q3)];
        for (w, e) in worst.iter_mut().zip(errs) {
            if e > w.0 {
                *w = (e, b);
            }
        }
        assert!(errs.iter().all(|e| *e < 1e-14), "β = {b:e}: errors {errs:?}");
        let fast = RingBessel::at(b);
        // ⟨sin²θ⟩ = (1 − I2/I0)/2 = (I1/I0)/β (the recurrence, exact), formed without cancellation.
        let sin2 = if b < 1.0 { 0.5 * (1.0 - q2) } else { r1 / b };
        assert!(rel(fast.sin2, sin2) < 1e-14, "β = {b:e}: sin² {} vs {sin2}", fast.sin2);
    }
    let names = ["i0e", "I1/I0", "1 − I1/I0", "I2/I0", "I3/I0"];
    for (name, (e, b)) in names.iter().zip(worst) {
        println!("worst relative error of {name}: {e:.2e} at β = {b:e}");
    }
}

#[test]
fn the_reference_table_holds_both_sides_of_every_seam() {
    let rows = reference_rows();
    let has = |b: f64| rows.iter().any(|r| r[0] == b);
    let seams = seams();
    assert!(seams.len() > 200, "{} seams", seams.len());
    for s in seams {
        let (lo, hi) = (s.next_down(), s.next_up());
        assert!(has(s) && has(lo) && has(hi), "seam {s} and its neighbours are in the table");
    }
}

#[test]
fn every_seam_is_continuous_and_monotonic() {
    for s in seams() {
        // Either side of the seam (one ulp, and 1e-15 relative), the values agree to 1e-14 …
        for b in [s.next_down(), s * (1.0 - 1e-15), s.next_up(), s * (1.0 + 1e-15)] {
            let (a, c) = (ratios(b), ratios(s));
            for (name, x, y) in
                [("i0e", a.i0e, c.i0e), ("1 − R1", a.s1, c.s1), ("R1", a.r1, c.r1), ("I2/I0", a.q2, c.q2)]
            {
                assert!(rel(x, y) < 1e-14, "{name} jumps at β = {s}: {x} vs {y}");
            }
        }
        // … and across it i0e and 1 − R1 decrease, R1 and I2/I0 increase (steps of 1e-9 β,
        // which change the functions by far more than their rounding).
        let [a, b, c] = [s * (1.0 - 1e-9), s, s * (1.0 + 1e-9)].map(ratios);
        assert!(a.i0e > b.i0e && b.i0e > c.i0e, "i0e not decreasing across β = {s}");
        assert!(a.s1 > b.s1 && b.s1 > c.s1, "1 − R1 not decreasing across β = {s}");
        assert!(a.r1 < b.r1 && b.r1 < c.r1, "R1 not increasing across β = {s}");
        assert!(a.q2 < b.q2 && b.q2 < c.q2, "I2/I0 not increasing across β = {s}");
    }
}

#[test]
fn reference_ratios_at_1_10_1000() {
    // docs REFERENCES table (arbitrary precision), to the 14 digits printed there.
    let table = [
        (1.0, 0.46575960759364, 0.44638996589653, 0.10722006820693, 0.017509693068811),
        (10.0, 0.12783333716343, 0.94859982595485, 0.81028003480903, 0.62448781203123),
        (1000.0, 0.012617240455891, 0.99949987487480, 0.99800100025025, 0.99550787087380),
    ];
    for (b, e0, r1, q2, q3) in table {
        let got = ratios(b);
        for (g, w) in [(got.i0e, e0), (got.r1, r1), (got.q2, q2), (got.q3, q3)] {
            assert!(rel(g, w) < 1e-13, "β = {b}: {g} vs {w}");
        }
    }
}

#[test]
fn the_forward_recurrence_loses_every_digit_at_small_beta_and_the_table_does_not() {
    let b = 1e-7;
    let r1 = ratios(b).r1;
    let forward = 1.0 - 2.0 * r1 / b; // I2/I0 = 1 − 2 R1/β
    let exact = b * b / 8.0 * (1.0 - b * b / 12.0);
    assert!(rel(forward, exact) > 1e-3, "forward recurrence unexpectedly accurate: {forward}");
    assert!(rel(ratios(b).q2, exact) < 1e-15);
}

#[test]
fn small_beta_limits() {
    for b in [1e-300, 1e-100, 1e-12, 1e-6] {
        let r = ratios(b);
        assert!(rel(r.r1, b / 2.0) < 1e-11);
        assert!(rel(r.q2, b * b / 8.0) < 1e-11 || b * b < 1e-300);
        assert!(rel(r.q3, b * b * b / 48.0) < 1e-11 || b * b * b < 1e-300);
        assert!(rel(r.i0e, 1.0 - b + 0.75 * b * b) < 1e-15);
    }
}

#[test]
fn large_beta_limits_and_no_overflow() {
    for b in [1e4, 1e6, 1e9, 1e12, 1e15, 1e100, 1e300] {
        let r = ratios(b);
        assert!(r.i0e.is_finite() && r.i0e > 0.0, "β = {b:e}: i0e = {}", r.i0e);
        // Hankel: √(2πβ) i0e = 1 + 1/(8β) + 9/(128β²) + 225/(3072β³) + …,
        // 1 − I1/I0 = 1/(2β) + 1/(8β²) + 1/(8β³) + 25/(128β⁴) + ….
        let x = 1.0 / b;
        let g = 1.0 + x * (0.125 + x * (9.0 / 128.0 + x * 225.0 / 3072.0));
        let s = x * (0.5 + x * (0.125 + x * (0.125 + x * 25.0 / 128.0)));
        assert!(rel(r.i0e * (2.0 * core::f64::consts::PI * b).sqrt(), g) < 1e-14, "β = {b:e}");
        assert!(rel(r.s1, s) < 1e-14, "β = {b:e}: 1 − R1 = {:e}", r.s1);
        assert!(r.q2.is_finite() && r.q3.is_finite() && r.r2.is_finite() && r.r3.is_finite());
    }
    let top = ratios(f64::MAX);
    assert!(top.i0e > 0.0 && top.i0e < 1e-150 && top.r1 == 1.0 && top.s1 > 0.0);
}

#[test]
fn independent_evaluations_agree() {
    for k in 0..400 {
        let b = 10f64.powf(-4.0 + 8.0 * k as f64 / 399.0);
        let r = ratios(b);
        let [c1, c2, c3] = reference::backward_recurrence(b);
        assert!(rel(r.r1, c1) < 1e-14, "β = {b}: R1 {} vs {c1}", r.r1);
        assert!(rel(r.r2, c2) < 1e-13, "β = {b}: R2 {} vs {c2}", r.r2);
        assert!(rel(r.r3, c3) < 1e-13, "β = {b}: R3 {} vs {c3}", r.r3);
        if b >= 40.0 {
            let [e0, s1, q2, q3] = reference::hankel(b);
            assert!(rel(r.i0e, e0) < 1e-14 && rel(r.s1, s1) < 1e-14, "β = {b}");
            assert!(rel(r.q2, q2) < 1e-14 && rel(r.q3, q3) < 1e-14, "β = {b}");
        }
    }
}

proptest! {
    #[test]
    fn prop_ratios_are_finite_ordered_and_bounded(e in -300.0f64..12.0) {
        let b = 10f64.powf(e);
        let r = ratios(b);
        prop_assert!(r.i0e > 0.0 && r.i0e <= 1.0);
        prop_assert!(0.0 <= r.q3 && r.q3 <= r.q2 && r.q2 <= r.r1 && r.r1 < 1.0);
        prop_assert!(r.s1 > 0.0 && r.s1 <= 1.0);
        prop_assert!((r.r1 + r.s1 - 1.0).abs() <= 2.3e-16);
        // Turán-type bound: R1 < β/(1 + β)·… is weaker; use I1/I0 < β/(√(β²+1)) (Amos).
        prop_assert!(r.r1 <= b / (1.0 + b * b).sqrt() * (1.0 + 1e-15));
        prop_assert!(i0e(b) == r.i0e);
    }

    #[test]
    fn prop_fast_ratios_match_backward_recurrence(b in 0.0f64..2000.0) {
        let r = ratios(b);
        let [c1, c2, c3] = reference::backward_recurrence(b);
        prop_assert!(rel(r.r1, c1) < 1e-14);
        prop_assert!(rel(r.q2, c1 * c2) < 1e-13);
        prop_assert!(rel(r.q3, c1 * c2 * c3) < 1e-13);
    }
}
