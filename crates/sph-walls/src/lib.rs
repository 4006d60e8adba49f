//! Ghost-particle walls for sph-core (in progress; see ARCHITECTURE.md).
