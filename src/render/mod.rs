//! 3D renderer (stub while building).
