//! Exact solutions the studies compare against.

pub mod riemann;
