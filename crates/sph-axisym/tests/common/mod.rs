//! Shared helpers of the integration tests: the reference table and random ring pairs.

#![allow(dead_code)]

/// One row of `tests/data/bessel_reference.csv`: `[beta, i0e, r1, s1, q2, q3]`.
pub fn reference_rows() -> Vec<[f64; 6]> {
    let text = include_str!("../data/bessel_reference.csv");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("beta"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse::<f64>().expect("number")).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5]]
        })
        .collect()
}

/// Relative error, with values below the smallest normal double compared absolutely.
pub fn rel(got: f64, want: f64) -> f64 {
    if want.abs() < 1e-300 { (got - want).abs() / 1e-300 } else { (got - want).abs() / want.abs() }
}
