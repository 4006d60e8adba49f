//! Exact solutions the studies compare against.

pub mod radial;
pub mod riemann;
pub mod sedov;
