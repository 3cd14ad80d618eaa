//! (being written: placeholder so the crate compiles while this module is built)

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    #[error("placeholder")]
    Placeholder,
}
