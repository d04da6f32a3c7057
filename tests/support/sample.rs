//! A tiny deterministic sampler for property tests that run natively and as wasm from the same
//! bodies (proptest does not run in the browser): splitmix64 and a few distributions, plus joint
//! vectors sampled *on* the bounds, not only inside. Include with
//! `#[path = "support/sample.rs"] mod sample;`.
#![allow(dead_code)]

use rm501_teachbox::kinematics::{JOINT_COUNT, JointLimits, Joints};

/// splitmix64 (Steele, Lea, Flood 2014): 64 bits of state, passes BigCrush, trivially seedable.
#[derive(Debug, Clone)]
pub struct Sampler(u64);

impl Sampler {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi].
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        (lo + (hi - lo) * self.unit()).clamp(lo.min(hi), lo.max(hi))
    }

    /// Log-uniform in [lo, hi], both > 0.
    pub fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp()
    }

    /// Uniform integer in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// `true` with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    /// +1 or −1.
    pub fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 { 1.0 } else { -1.0 }
    }

    /// A uniformly random angle in (−π, π].
    pub fn angle(&mut self) -> f64 {
        self.range(-std::f64::consts::PI, std::f64::consts::PI)
    }

    /// One element of a slice.
    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }

    /// Joint `i` (0-based) within its range, often exactly on a bound: the minimum or maximum
    /// exactly (15 % each), within 10⁻⁶° inside a bound (7.5 % each), a special value (5 %), or
    /// uniform inside. For J3 the maximum is the straight elbow θ3 = 0 and "inside a bound" is
    /// θ3 within 10⁻⁶° of 0.
    pub fn joint_on_bounds(&mut self, limits: &JointLimits, i: usize) -> f64 {
        let (lo, hi) = (limits.min_rad[i], limits.max_rad[i]);
        let hair = self.unit() * 1e-6_f64.to_radians();
        let special: &[f64] = match i {
            0 => &[0.0, 90.0, -90.0],
            1 => &[0.0, 90.0],
            2 => &[-1e-7, -45.0],
            3 => &[0.0, 45.0, -45.0],
            _ => &[0.0, 90.0, -90.0, 179.999_999_9, -179.999_999_9],
        };
        match self.below(40) {
            0..=5 => lo,
            6..=11 => hi,
            12..=14 => lo + hair,
            15..=17 => hi - hair,
            18..=19 => self.pick(special).to_radians().clamp(lo, hi),
            _ => self.range(lo, hi),
        }
    }

    /// Every joint independently from [`Sampler::joint_on_bounds`].
    pub fn joints_on_bounds(&mut self, limits: &JointLimits) -> Joints {
        let rad: [f64; JOINT_COUNT] = std::array::from_fn(|i| self.joint_on_bounds(limits, i));
        Joints::from_rad(rad).expect("finite")
    }

    /// Every joint uniform in its range widened by `margin_rad` on both sides (out of limits too).
    pub fn joints_around(&mut self, limits: &JointLimits, margin_rad: f64) -> Joints {
        let rad: [f64; JOINT_COUNT] = std::array::from_fn(|i| {
            self.range(
                limits.min_rad[i] - margin_rad,
                limits.max_rad[i] + margin_rad,
            )
        });
        Joints::from_rad(rad).expect("finite")
    }
}
