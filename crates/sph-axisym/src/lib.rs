//! Petschek–Libersky axisymmetric SPH (in progress; see ARCHITECTURE.md).
