//! clamp
