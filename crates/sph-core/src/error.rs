//! The crate's error type: every bad input or numerical failure names what went wrong.

/// Errors returned by sph-core.
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SphError {
    /// A parameter is outside its valid range (e.g. `h ≤ 0`, `c0 ≤ 0`, `γ ≤ 0`).
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name as the user wrote it.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What the valid range is.
        reason: &'static str,
    },
    /// A particle field holds an invalid value at set-up (non-finite, non-positive mass …).
    #[error("invalid particle {id}: field `{field}` = {value} ({reason})")]
    InvalidParticle {
        /// Stable particle id.
        id: u64,
        /// Field name (`x`, `v`, `m`, `rho`, `h`, `u` …).
        field: &'static str,
        /// Offending value (a component for vectors).
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// The particle set is empty.
    #[error("the particle set is empty")]
    EmptyParticleSet,
    /// A lattice does not fit the requested box.
    #[error("lattice does not fit: {what} (box {length} along axis {axis}, spacing {spacing})")]
    LatticeDoesNotFit {
        /// What failed.
        what: &'static str,
        /// Axis index.
        axis: usize,
        /// Box length along the axis.
        length: f64,
        /// Lattice spacing.
        spacing: f64,
    },
    /// A periodic axis is shorter than three kernel supports, which the cell list needs so
    /// that a particle never sees two images of the same neighbour.
    #[error("periodic axis {axis} of length {length} is shorter than 3 kernel supports ({support})")]
    PeriodicBoxTooSmall {
        /// Axis index.
        axis: usize,
        /// Periodic length.
        length: f64,
        /// Kernel support radius.
        support: f64,
    },
    /// The particles spread over more cells than the cell list will allocate.
    #[error("the particles span {cells} cells (limit {limit}); extent {extent:?}")]
    DomainTooSparse {
        /// Number of cells that would be needed.
        cells: u64,
        /// The limit.
        limit: u64,
        /// Bounding-box extent per axis.
        extent: Vec<f64>,
    },
    /// A run produced a non-finite or runaway value.
    #[error("run diverged at step {step}, t = {time}: particle {id} has {field} = {value} ({reason})")]
    Diverged {
        /// Steps taken when the value appeared: the 1-based number of the step that produced
        /// it, equal to `Solver::step_count()` of the bad state the solver is left in.
        step: u64,
        /// Simulated time of that state (`Solver::time()`).
        time: f64,
        /// Stable particle id.
        id: u64,
        /// Field name.
        field: &'static str,
        /// Offending value.
        value: f64,
        /// Which check fired.
        reason: &'static str,
    },
    /// A ghost source (a walls crate) failed; its message names the wall or body.
    #[error("boundary: {message}")]
    GhostSource {
        /// The ghost source's own error message.
        message: String,
    },
    /// A material keeps per-particle state, which the ghosts must carry mirrored, and the
    /// ghost source does not give what that needs (an image per ghost).
    #[error("the material keeps per-particle state, which the ghosts must mirror, but {reason}")]
    GhostImages {
        /// What is missing.
        reason: String,
    },
    /// Consistent smoothing lengths (`SmoothingLength::Consistent`) did not settle.
    #[error(
        "the smoothing lengths did not converge to their densities in {iterations} iterations (largest relative change {change}, tolerance {tolerance})"
    )]
    SmoothingLengths {
        /// Iterations made.
        iterations: usize,
        /// The largest relative change of the last iteration.
        change: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// A time step could not be chosen (no finite criterion, or below the floor).
    #[error("time step {dt} at t = {time} is not usable ({reason})")]
    BadTimeStep {
        /// The step that was computed.
        dt: f64,
        /// Simulated time.
        time: f64,
        /// Why.
        reason: &'static str,
    },
}

/// Result alias.
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
pub type Result<T, E = SphError> = core::result::Result<T, E>;

/// Checks `value > 0` and finite; otherwise an [`SphError::InvalidParameter`].
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
pub fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SphError::InvalidParameter { name, value, reason: "must be finite and > 0" })
    }
}

/// Checks `value ≥ 0` and finite.
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
pub fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SphError::InvalidParameter { name, value, reason: "must be finite and ≥ 0" })
    }
}

/// Checks that `value` is finite.
///
/// Explained in [docs: usage.md, A minimal run](sph-docs:usage.html#a-minimal-run).
pub fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SphError::InvalidParameter { name, value, reason: "must be finite" })
    }
}
