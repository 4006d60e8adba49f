//! The example scenes shipped with `sph` (`sph examples`), embedded in the binary.

/// Every example: file name and text.
///
/// [docs: scene-files.md §1](sph-docs:scene-files.html#1-running-a-scene).
pub const ALL: &[(&str, &str)] = &[
    ("dam-break-2d.toml", include_str!("../scenes/dam-break-2d.toml")),
    ("dam-break-3d.toml", include_str!("../scenes/dam-break-3d.toml")),
    ("flap-2d.toml", include_str!("../scenes/flap-2d.toml")),
    ("sloshing-tank-2d.toml", include_str!("../scenes/sloshing-tank-2d.toml")),
    ("dam-break-obstacle-2d.toml", include_str!("../scenes/dam-break-obstacle-2d.toml")),
    ("lid-driven-cavity-2d.toml", include_str!("../scenes/lid-driven-cavity-2d.toml")),
    ("column-collapse-rz.toml", include_str!("../scenes/column-collapse-rz.toml")),
    ("taylor-bar-rz.toml", include_str!("../scenes/taylor-bar-rz.toml")),
    ("taylor-bar-3d.toml", include_str!("../scenes/taylor-bar-3d.toml")),
    ("rubber-rings-2d.toml", include_str!("../scenes/rubber-rings-2d.toml")),
    ("cantilever-2d.toml", include_str!("../scenes/cantilever-2d.toml")),
    ("sedov-blast-rz.toml", include_str!("../scenes/sedov-blast-rz.toml")),
    ("noh-implosion-rz.toml", include_str!("../scenes/noh-implosion-rz.toml")),
    ("sedov-blast-2d.toml", include_str!("../scenes/sedov-blast-2d.toml")),
    ("sod-shock-tube-1d.toml", include_str!("../scenes/sod-shock-tube-1d.toml")),
];

/// The example named `name` (with or without `.toml`).
///
/// [docs: scene-files.md §1](sph-docs:scene-files.html#1-running-a-scene).
pub fn get(name: &str) -> Option<&'static str> {
    ALL.iter().find(|(n, _)| *n == name || n.trim_end_matches(".toml") == name).map(|(_, t)| *t)
}
