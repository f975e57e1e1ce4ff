//! Wheel and rail profiles (in progress).
