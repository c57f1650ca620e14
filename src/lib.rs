//! Host package for the workspace-level `examples/` and `tests/` of bfm. It has no API of
//! its own; depend on the `bfm` facade or the individual `bfm-*` crates instead.
