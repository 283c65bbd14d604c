//! The `fuzzy` crate (see docs/architecture.md).
