//! Cross-crate integration tests of armctl live in `tests/tests/`; this
//! library holds only helpers they share.
