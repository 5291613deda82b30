//! Command-line interface (being written).
pub fn main() -> i32 {
    0
}
