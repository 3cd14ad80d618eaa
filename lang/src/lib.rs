//! The .pmo syntax (being written).
