//! clamp-weights (filled by its own issue).
