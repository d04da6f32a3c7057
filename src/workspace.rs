//! The workspace limit of motion: the table top (*Tischplatte*).
//!
//! The RM-501 stands on a table; z = 0 of the BKS is its top. A move (jog, hold-to-jog, typed
//! move, stored position, program line) whose target puts the TCP or the wrist point below the
//! table top plus a clearance, *and* lower than where that point starts, is refused
//! ([`Refusal::BelowTable`]). A pose already below (typed in, or loaded) can always be left
//! upwards. The forward and inverse kinematics (`rm501 fk`, `rm501 ik`) are not affected: their
//! `kind` and `within_limits` mean the joint ranges only.

use crate::kinematics::{Geometry, Joints, forward, link_frames};
use crate::refusal::Refusal;
use serde::Serialize;

/// Slack for "lower than at the start", mm (a jog along x keeps z only to rounding).
pub const TABLE_TOL_MM: f64 = 1e-9;
/// The largest clearance accepted, mm.
pub const MAX_TABLE_CLEARANCE_MM: f64 = 500.0;

named_enum! {
    /// Which point of the arm a table check is about.
    pub enum TablePoint {
        /// The tool centre point.
        Tcp = "tcp",
        /// The wrist point (on the J4 axis).
        Wrist = "wrist",
    }
}

/// The table top as a limit: z ≥ `clearance_mm` for the TCP and the wrist point.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct TableLimit {
    /// Height above z = 0 that the points must keep, mm (default 0: the table top itself).
    pub clearance_mm: f64,
}

impl TableLimit {
    /// No table at all (an arm mounted at a wall; the tests of the joint limits alone).
    pub const NONE: Self = Self {
        clearance_mm: f64::NEG_INFINITY,
    };

    /// The heights (mm) of the TCP and the wrist point at `joints`.
    pub fn heights_mm(geometry: &Geometry, joints: &Joints) -> [(TablePoint, f64); 2] {
        [
            (TablePoint::Tcp, forward(geometry, joints).translation.z),
            (
                TablePoint::Wrist,
                link_frames(geometry, joints).wrist.translation.z,
            ),
        ]
    }

    /// Whether a move from `from` to `to` may be made.
    ///
    /// # Errors
    /// [`Refusal::BelowTable`] for the first point (TCP, then wrist) that would end below the
    /// table top and lower than it starts.
    pub fn check(&self, geometry: &Geometry, from: &Joints, to: &Joints) -> Result<(), Refusal> {
        let start = Self::heights_mm(geometry, from);
        let end = Self::heights_mm(geometry, to);
        for ((point, z_from), (_, z_to)) in start.into_iter().zip(end) {
            if z_to < self.clearance_mm - TABLE_TOL_MM && z_to < z_from - TABLE_TOL_MM {
                return Err(Refusal::BelowTable {
                    point,
                    z_mm: z_to,
                    clearance_mm: self.clearance_mm,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Robot;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn below_is_refused_only_when_going_lower() {
        let g = Robot::default().geometry;
        let table = TableLimit::default();
        let high = Joints::from_deg([0.0, 60.0, -60.0, -60.0, 0.0]).unwrap();
        // Shoulder down, tool straight down: TCP at z ≈ −162.8 and ≈ −213.6 mm.
        let low = Joints::from_deg([0.0, -20.0, -30.0, -40.0, 0.0]).unwrap();
        let lower = Joints::from_deg([0.0, -30.0, -30.0, -30.0, 0.0]).unwrap();
        let z = |j: &Joints| TableLimit::heights_mm(&g, j)[0].1;
        assert!(
            z(&lower) < z(&low) && z(&low) < -150.0,
            "{} {}",
            z(&low),
            z(&lower)
        );
        assert!(TableLimit::heights_mm(&g, &low)[0].1 < 0.0);
        let refused = table.check(&g, &high, &low).unwrap_err();
        assert!(
            matches!(refused, Refusal::BelowTable { point: TablePoint::Tcp, z_mm, clearance_mm } if z_mm < 0.0 && clearance_mm == 0.0)
        );
        // From below, up is allowed, further down is not.
        assert!(table.check(&g, &low, &high).is_ok());
        assert!(table.check(&g, &lower, &low).is_ok());
        assert!(table.check(&g, &low, &lower).is_err());
        // A clearance raises the limit.
        let raised = TableLimit {
            clearance_mm: 300.0,
        };
        let h = TableLimit::heights_mm(&g, &high)[0].1;
        assert!(h < 300.0 && h > 0.0);
        let a_bit_lower = Joints::from_deg([0.0, 59.0, -60.0, -60.0, 0.0]).unwrap();
        assert!(raised.check(&g, &high, &a_bit_lower).is_err());
        assert!(table.check(&g, &high, &a_bit_lower).is_ok());
    }
}
