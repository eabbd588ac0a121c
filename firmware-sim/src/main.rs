//! Firmware placeholder.
fn main() {}
