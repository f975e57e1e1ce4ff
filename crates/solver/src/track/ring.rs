//! Periodic ballasted track section (placeholder; see the track issue).
