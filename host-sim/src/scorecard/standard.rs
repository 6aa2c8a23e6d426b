//! The standard matrix (placeholder).
