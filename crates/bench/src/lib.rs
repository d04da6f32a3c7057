//! Benchmarks only: see `benches/kinematics.rs` (`cargo xtask bench`).
