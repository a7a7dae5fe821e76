//! A short-range downward line detector: a few points just under the
//! bumper that report painted ground (the proposed emergency path
//! following layer, seed 000 "Navigation …" §5.3, Figure 5.1).

use crate::pose::Pose;
use armyant_core::Real;
use serde::{Deserialize, Serialize};

/// Detector spots in the vehicle frame (x ahead, y left, metres).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineDetector {
    /// Where each spot looks.
    pub spots: Vec<(Real, Real)>,
}

impl LineDetector {
    /// Reads every spot into `out` (`true` = paint under it).
    pub fn read(&self, pose: Pose, paint: &dyn Fn(Real, Real) -> bool, out: &mut [bool]) {
        let (s, c) = pose.theta.sin_cos();
        for (o, &(x, y)) in out.iter_mut().zip(&self.spots) {
            *o = paint(pose.x + x * c - y * s, pose.y + x * s + y * c);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_spot_over_the_paint_fires() {
        let d = LineDetector {
            spots: vec![(1.0, 0.5), (1.0, -0.5)],
        };
        let mut out = [false; 2];
        d.read(Pose::new(0.0, 0.0, 0.0), &|_, y| y > 0.4, &mut out);
        assert_eq!(out, [true, false]);
    }
}
