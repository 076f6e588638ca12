//! Placeholder: filled by the invalid-case table.
