//! The tracking line's constant-velocity Kalman filter (SPEC §9: "predicts
//! [the latest image result] forward over the extra delay with a Kalman
//! filter"), on nalgebra static matrices.
//!
//! State `[px, py, vx, vy]`, measurement `[px, py]`. Process noise is
//! continuous white-noise acceleration of spectral density `q` (per axis
//! `q·[[dt³/3, dt²/2], [dt²/2, dt]]`), measurement noise `r·I`. The update
//! uses the Joseph form, and the covariance is re-symmetrised after each
//! step, so it stays symmetric positive semi-definite (a property test
//! checks it). Missed frames are handled by predicting over the longer gap.

use nalgebra::{Matrix2, Matrix2x4, Matrix4, Vector2, Vector4};

/// A 2D constant-velocity Kalman filter.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantVelocity {
    /// State estimate `[px, py, vx, vy]`.
    pub x: Vector4<f64>,
    /// State covariance.
    pub p: Matrix4<f64>,
    /// White-noise acceleration spectral density (units²/time³).
    pub q: f64,
    /// Measurement variance per axis (units²).
    pub r: f64,
}

const H: Matrix2x4<f64> = Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0);

impl ConstantVelocity {
    /// A filter at `x0` with covariance `p0`.
    pub fn new(x0: Vector4<f64>, p0: Matrix4<f64>, q: f64, r: f64) -> Self {
        ConstantVelocity { x: x0, p: p0, q, r }
    }

    /// A filter started from a first measurement `z`: position `z` with
    /// variance `r`, velocity 0 with variance `v_var`.
    pub fn from_measurement(z: Vector2<f64>, v_var: f64, q: f64, r: f64) -> Self {
        let x = Vector4::new(z.x, z.y, 0.0, 0.0);
        let p = Matrix4::from_diagonal(&Vector4::new(r, r, v_var, v_var));
        ConstantVelocity { x, p, q, r }
    }

    /// The transition over `dt`.
    pub fn transition(dt: f64) -> Matrix4<f64> {
        let mut f = Matrix4::identity();
        f[(0, 2)] = dt;
        f[(1, 3)] = dt;
        f
    }

    /// The process noise over `dt`.
    pub fn process_noise(&self, dt: f64) -> Matrix4<f64> {
        let (a, b, c) = (dt * dt * dt / 3.0, dt * dt / 2.0, dt);
        let mut q = Matrix4::zeros();
        for (i, j) in [(0, 2), (1, 3)] {
            q[(i, i)] = a * self.q;
            q[(i, j)] = b * self.q;
            q[(j, i)] = b * self.q;
            q[(j, j)] = c * self.q;
        }
        q
    }

    /// Advances the estimate by `dt` (≥ 0).
    pub fn predict(&mut self, dt: f64) {
        let f = Self::transition(dt);
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + self.process_noise(dt);
        self.symmetrise();
    }

    /// Folds in a position measurement `z` (Joseph form).
    pub fn update(&mut self, z: Vector2<f64>) {
        let r = Matrix2::identity() * self.r;
        let pht = self.p * H.transpose();
        let s = H * pht + r;
        let Some(s_inv) = s.try_inverse() else {
            return;
        };
        let k = pht * s_inv;
        self.x += k * (z - H * self.x);
        let ikh = Matrix4::identity() - k * H;
        self.p = ikh * self.p * ikh.transpose() + k * r * k.transpose();
        self.symmetrise();
    }

    /// Position predicted `dt` ahead, without changing the filter
    /// (SPEC §9: `x_t = x_{t−λ−κ} + v·(λ+κ)`).
    pub fn position_ahead(&self, dt: f64) -> Vector2<f64> {
        Vector2::new(self.x[0] + self.x[2] * dt, self.x[1] + self.x[3] * dt)
    }

    /// Velocity estimate.
    pub fn velocity(&self) -> Vector2<f64> {
        Vector2::new(self.x[2], self.x[3])
    }

    fn symmetrise(&mut self) {
        self.p = (self.p + self.p.transpose()) * 0.5;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_free_constant_velocity_is_learnt_exactly_enough_to_predict() {
        let mut kf = ConstantVelocity::from_measurement(Vector2::new(0.0, 0.0), 1e6, 1e-9, 1e-6);
        for k in 1..50 {
            let t = k as f64 * 33.0;
            kf.predict(33.0);
            kf.update(Vector2::new(0.2 * t, -0.1 * t));
        }
        let ahead = kf.position_ahead(151.0);
        let t = 49.0 * 33.0 + 151.0;
        assert!((ahead.x - 0.2 * t).abs() < 1e-3, "{ahead}");
        assert!((ahead.y + 0.1 * t).abs() < 1e-3, "{ahead}");
    }

    #[test]
    fn a_missed_frame_is_bridged_by_a_longer_prediction() {
        let mut kf = ConstantVelocity::from_measurement(Vector2::new(0.0, 0.0), 1e6, 1e-9, 1e-6);
        let mut t = 0.0;
        for gap in [33.0, 33.0, 66.0, 33.0, 99.0, 33.0] {
            t += gap;
            kf.predict(gap);
            kf.update(Vector2::new(0.5 * t, 0.0));
        }
        assert!((kf.velocity().x - 0.5).abs() < 1e-6);
    }
}
