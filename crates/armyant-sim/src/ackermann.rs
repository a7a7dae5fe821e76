//! Ackermann-like kinematics for a three-wheeled cart (one steered front
//! wheel, driven rear axle): the bicycle model about the rear axle, with a
//! steering limit, a steering rate limit and a speed limit (SPEC §5.5:
//! 8 km/h on the course).

use crate::pose::{Pose, wrap_angle};
use armyant_core::Real;
use serde::{Deserialize, Serialize};

/// The cart's geometry and limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AckermannCart {
    /// Front wheel to rear axle (m).
    pub wheelbase: Real,
    /// Largest steering angle either way (rad).
    pub max_steer: Real,
    /// Largest steering rate (rad/s): the linear actuator is not instant.
    pub max_steer_rate: Real,
    /// Speed limit (m/s), either direction.
    pub max_speed: Real,
}

/// The cart's moving state: pose plus the current steering angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CartState {
    /// Rear-axle pose.
    pub pose: Pose,
    /// Current steering angle (rad).
    pub steer: Real,
}

impl AckermannCart {
    /// Advances `state` by `dt` toward the commanded steering angle at the
    /// commanded speed (both clamped to the limits).
    pub fn step(&self, state: CartState, speed: Real, steer: Real, dt: Real) -> CartState {
        let target = steer.clamp(-self.max_steer, self.max_steer);
        let dmax = self.max_steer_rate * dt;
        let delta = state.steer + (target - state.steer).clamp(-dmax, dmax);
        let v = speed.clamp(-self.max_speed, self.max_speed);
        let omega = v * delta.tan() / self.wheelbase;
        let th = state.pose.theta;
        // Exact arc for constant v and omega over dt (straight line when omega ≈ 0).
        let (x, y) = if omega.abs() < 1e-9 {
            (
                state.pose.x + v * dt * th.cos(),
                state.pose.y + v * dt * th.sin(),
            )
        } else {
            let r = v / omega;
            let th1 = th + omega * dt;
            (
                state.pose.x + r * (th1.sin() - th.sin()),
                state.pose.y - r * (th1.cos() - th.cos()),
            )
        };
        CartState {
            pose: Pose::new(x, y, wrap_angle(th + omega * dt)),
            steer: delta,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cart() -> AckermannCart {
        AckermannCart {
            wheelbase: 1.5,
            max_steer: 0.5,
            max_steer_rate: 10.0,
            max_speed: 2.22,
        }
    }

    #[test]
    fn the_speed_limit_caps_the_distance_covered() {
        let s = cart().step(CartState::default(), 100.0, 0.0, 1.0);
        assert!((s.pose.x - 2.22).abs() < 1e-12);
    }

    #[test]
    fn constant_steering_drives_a_circle_of_the_bicycle_model_radius() {
        let c = cart();
        let mut s = CartState {
            pose: Pose::default(),
            steer: 0.3,
        };
        let r = c.wheelbase / 0.3f64.tan();
        let n = 1000;
        let period = std::f64::consts::TAU * r / 1.0;
        for _ in 0..n {
            s = c.step(s, 1.0, 0.3, period / n as Real);
        }
        assert!(s.pose.x.hypot(s.pose.y) < 1e-6, "{:?}", s.pose);
    }
}
