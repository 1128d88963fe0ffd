//! clamp-solvers (filled by its own issue).
