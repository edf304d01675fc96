//! (adapter, to be written)
