//! (vector fields; filled by the fields work)
