//! The `screw` crate (see docs/architecture.md).
