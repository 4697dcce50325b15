//! The bend benchmark (being written).
fn main() {}
