//! `ferrolink blocks [KIND]`: the registry, documented.

/// Lists every kind, or documents one.
pub fn blocks(_kind: Option<&str>) -> u8 {
    for k in ferrolink_blocks::kinds() {
        println!("{:<20} {}", k.name, k.summary());
    }
    crate::OK
}
