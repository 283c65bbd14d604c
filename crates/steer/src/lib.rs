//! The `steer` crate (see docs/architecture.md).
