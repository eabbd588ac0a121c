//! Shading: Phong's reflection model.

pub mod phong;
