//! The `testbed` crate (see docs/architecture.md).
