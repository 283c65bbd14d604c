//! The `lie` crate (see docs/architecture.md).
