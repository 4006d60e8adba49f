//! The example scenes shipped with `sph` (`sph examples`), embedded in the binary.

/// Every example: file name and text.
pub const ALL: &[(&str, &str)] = &[
    ("dam-break-2d.toml", include_str!("../scenes/dam-break-2d.toml")),
    ("dam-break-3d.toml", include_str!("../scenes/dam-break-3d.toml")),
    ("flap-2d.toml", include_str!("../scenes/flap-2d.toml")),
];

/// The example named `name` (with or without `.toml`).
pub fn get(name: &str) -> Option<&'static str> {
    ALL.iter().find(|(n, _)| *n == name || n.trim_end_matches(".toml") == name).map(|(_, t)| *t)
}
