//! Helper mathematics of the task (package `ROBOTER_MATHE`): degrees ↔ radians (`BOGEN`, `GRAD`),
//! `ISNULL`, `WURZEL` and `ATAN2` with tolerances. The Ada original raised `WURZEL_ERROR` and
//! `ATAN2_ERROR`; here they are typed [`MathError`]s.

use std::f64::consts::PI;
use std::fmt;

/// Degrees → radians (the task's `BOGEN`).
#[inline]
pub fn radians(deg: f64) -> f64 {
    deg.to_radians()
}

/// Radians → degrees (the task's `GRAD`).
#[inline]
pub fn degrees(rad: f64) -> f64 {
    rad.to_degrees()
}

/// `true` when `|value| ≤ tolerance` (the task's `ISNULL`). NaN is never null.
#[inline]
pub fn is_null(value: f64, tolerance: f64) -> bool {
    value.abs() <= tolerance
}

/// Errors of the helper mathematics (the Ada exceptions of `ROBOTER_MATHE`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MathError {
    /// `WURZEL_ERROR`: the radicand is below `−tolerance`.
    NegativeRadicand { value: f64, tolerance: f64 },
    /// `ATAN2_ERROR`: numerator and denominator are both within `tolerance` of 0.
    Atan2Undefined {
        numerator: f64,
        denominator: f64,
        tolerance: f64,
    },
    /// An argument was NaN or infinite.
    NotFinite,
}

impl fmt::Display for MathError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NegativeRadicand { value, tolerance } => {
                write!(f, "square root of {value} (below −{tolerance})")
            }
            Self::Atan2Undefined {
                numerator,
                denominator,
                tolerance,
            } => write!(
                f,
                "atan2({numerator}, {denominator}) is undefined: both are within {tolerance} of 0"
            ),
            Self::NotFinite => write!(f, "argument is not a finite number"),
        }
    }
}

impl std::error::Error for MathError {}

/// Square root where `−tolerance ≤ value < 0` counts as 0 (the task's `WURZEL`).
///
/// # Errors
/// [`MathError::NegativeRadicand`] below `−tolerance`, [`MathError::NotFinite`] for NaN/∞.
pub fn sqrt_tol(value: f64, tolerance: f64) -> Result<f64, MathError> {
    if !value.is_finite() {
        return Err(MathError::NotFinite);
    }
    if value >= 0.0 {
        Ok(value.sqrt())
    } else if value >= -tolerance {
        Ok(0.0)
    } else {
        Err(MathError::NegativeRadicand { value, tolerance })
    }
}

/// Four-quadrant arc tangent of `numerator / denominator` (the task's `ATAN2`).
///
/// Its NULLUMGEBUNG is a square: undefined when *each* argument is within `tolerance` of 0. The
/// kinematics and the correction do not call it: they decide whether a vector is zero before
/// taking its angle, on the vector's length and at the precision that vector is known to — the
/// Rückwärtsrechnung on the projected frame, where p⁰ and a⁰ are exactly 0 when within their
/// (relative) precision of 0; the Δ correction with `|p⁰| ≤ P0_ZERO_TOL_MM` and
/// `|a⁰| ≤ A0_ZERO_TOL` (a disc). ARCHITECTURE.md ("The task's ATAN2") says why.
///
/// ```
/// use rm501_teachbox::math::{atan2_tol, MathError};
/// assert!((atan2_tol(1.0, 1.0, 1e-9).unwrap() - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
/// assert!(matches!(atan2_tol(0.0, 1e-12, 1e-9), Err(MathError::Atan2Undefined { .. })));
/// ```
///
/// # Errors
/// [`MathError::Atan2Undefined`] when both arguments are within `tolerance` of 0,
/// [`MathError::NotFinite`] for NaN/∞.
pub fn atan2_tol(numerator: f64, denominator: f64, tolerance: f64) -> Result<f64, MathError> {
    if !numerator.is_finite() || !denominator.is_finite() {
        return Err(MathError::NotFinite);
    }
    if is_null(numerator, tolerance) && is_null(denominator, tolerance) {
        return Err(MathError::Atan2Undefined {
            numerator,
            denominator,
            tolerance,
        });
    }
    Ok(numerator.atan2(denominator))
}

/// Wraps an angle into (−π, π].
pub fn wrap_pi(angle_rad: f64) -> f64 {
    if angle_rad > -PI && angle_rad <= PI {
        return angle_rad; // the common case, without a division
    }
    let mut a = angle_rad.rem_euclid(2.0 * PI); // [0, 2π)
    if a > PI {
        a -= 2.0 * PI;
    }
    a
}

/// The representative of `angle_rad + k·2π` nearest to `reference_rad`.
pub fn nearest_turn(angle_rad: f64, reference_rad: f64) -> f64 {
    reference_rad + wrap_pi(angle_rad - reference_rad)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn degrees_round_trip() {
        assert_eq!(degrees(radians(90.0)), 90.0);
        assert!((radians(180.0) - PI).abs() < 1e-15);
    }

    #[test]
    fn wurzel_semantics() {
        assert_eq!(sqrt_tol(4.0, 1e-9), Ok(2.0));
        assert_eq!(sqrt_tol(-1e-10, 1e-9), Ok(0.0));
        assert!(matches!(
            sqrt_tol(-1e-3, 1e-9),
            Err(MathError::NegativeRadicand { .. })
        ));
        assert_eq!(sqrt_tol(f64::NAN, 1e-9), Err(MathError::NotFinite));
    }

    #[test]
    fn atan2_semantics() {
        assert!((atan2_tol(0.0, -1.0, 1e-9).unwrap() - PI).abs() < 1e-15);
        assert!(atan2_tol(1e-10, -1e-10, 1e-9).is_err());
        assert_eq!(
            atan2_tol(f64::INFINITY, 1.0, 1e-9),
            Err(MathError::NotFinite)
        );
    }

    #[test]
    fn the_nullumgebung_is_a_square() {
        // Both components within the tolerance: undefined, although the vector is longer than it
        // (|(0.9, 0.9)·10⁻⁹| ≈ 1.27·10⁻⁹). The correction's on-axis and tool-vertical tests are on
        // the length, so they call this vector defined: the two rules differ at the corners.
        let (x, y, tol): (f64, f64, f64) = (0.9e-9, 0.9e-9, 1e-9);
        assert!(x.hypot(y) > tol);
        assert!(matches!(
            atan2_tol(y, x, tol),
            Err(MathError::Atan2Undefined { .. })
        ));
        assert!(atan2_tol(0.0, 1.1e-9, tol).is_ok());
    }

    #[test]
    fn wrapping() {
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(0.5) - 0.5).abs() < 1e-15);
        assert!((nearest_turn(radians(-179.0), radians(179.0)) - radians(181.0)).abs() < 1e-12);
    }
}
