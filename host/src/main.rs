//! The `obscura` command-line tool.
fn main() {}
