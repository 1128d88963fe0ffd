//! clamp-jaco2 (filled by its own issue).
