//! Timoshenko beam modal properties (placeholder; see the track issue).
