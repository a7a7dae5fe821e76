//! Error detection in distributed load bearing (seed §V-A, Fig. 14,
//! Table IV).
//!
//! Each agent's feedback gain `A_i` is a linear map of its vertical force
//! sensor onto `[0.7, 1.3]` ("maximum and minimum values of the sensor
//! output corresponds to gains 1.3 and 0.7"). Agents compare what they
//! broadcast, `A_i x_i`, with what they hear: the predecessor in a ring,
//! the average of the others in full coupling. An agent whose |e| passes a
//! threshold broadcasts a warning.

use armyant_core::Real;

/// Lowest feedback gain, at the sensor's minimum (seed §V-A, footnote 7).
pub const GAIN_MIN: Real = 0.7;
/// Highest feedback gain, at the sensor's maximum (seed §V-A, footnote 7).
pub const GAIN_MAX: Real = 1.3;

/// The linear sensor-to-gain map: `force` in `[0, 1]` of the sensor range
/// → `A` in `[0.7, 1.3]` (clamped).
pub fn gain_from_force(force: Real) -> Real {
    GAIN_MIN + (GAIN_MAX - GAIN_MIN) * force.clamp(0.0, 1.0)
}

/// Error signals `e_i` of every active agent, given the broadcasts
/// `y_j = A_j x_j`: ring `e_i = y_i − y_{pred(i)}`, full `e_i = y_i −
/// mean_{j≠i} y_j`.
pub fn error_signals(y: &[Real], ring: bool) -> Vec<Real> {
    let n = y.len();
    let s: Real = y.iter().sum();
    (0..n)
        .map(|i| {
            if ring {
                y[i] - y[(i + n - 1) % n]
            } else if n > 1 {
                y[i] - (s - y[i]) / (n - 1) as Real
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sensor_range_maps_onto_the_gain_range() {
        assert_eq!(gain_from_force(0.0), GAIN_MIN);
        assert_eq!(gain_from_force(1.0), GAIN_MAX);
        assert!((gain_from_force(0.5) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn equal_signals_give_no_error_in_either_topology() {
        let y = [0.4; 5];
        assert!(error_signals(&y, true).iter().all(|e| e.abs() < 1e-15));
        assert!(error_signals(&y, false).iter().all(|e| e.abs() < 1e-15));
    }
}
