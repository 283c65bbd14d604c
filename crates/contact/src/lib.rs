//! The `contact` crate (see docs/architecture.md).
