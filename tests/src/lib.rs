//! Shared helpers for the workspace integration tests.

pub mod firmware;
pub mod json;
pub mod report;
