//! (free Lie algebra; filled by the algebra work)
