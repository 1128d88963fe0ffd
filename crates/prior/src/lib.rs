//! clamp-prior (filled by its own issue).
