//! # sph: scene files and the `sph` command
//!
//! A simulation a user can run without writing Rust: a TOML scene file ([`spec`]) read and
//! checked with every error at its line and column ([`load`], [`validate`]), built into a
//! monomorphised solver of sph-core and sph-walls (one dispatch per run, [`dispatch`]; r–z
//! scenes through sph-axisym, [`rz`]; elastic–plastic solids, [`solid`]), and
//! run ([`run`]) with VTK output ParaView opens ([`vtk`]), a time series of probes
//! ([`probes`]), checkpoints and resume ([`checkpoint`]). Docs page `scene-files.md`.

pub mod build;
pub mod checkpoint;
pub mod dispatch;
pub mod examples;
pub mod gas;
pub mod load;
pub mod probes;
pub mod run;
pub mod rz;
pub mod snapshot_fields;
pub mod solid;
pub mod spec;
pub mod validate;
pub mod vtk;
pub mod wall_force;

pub use load::{Scene, SceneError, load_file, load_str};
