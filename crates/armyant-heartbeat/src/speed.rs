//! Global speed control: the frequency-to-speed converter (seed §IV).
//!
//! "We can set a frequency trip point that is slightly greater than any free
//! frequency in a network … Our motor control algorithm issues a 'do nothing'
//! command when voltages at or below the voltage corresponding to the
//! frequency trip point are received … Only then does the velocity command
//! to the motor change proportionally with the heartbeat frequency."

use armyant_core::Real;

/// Frequency-to-speed conversion with a trip point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedConverter {
    /// Frequency (rad per time unit) at or below which the command is "do
    /// nothing" (speed 0).
    pub trip: Real,
    /// Speed per unit of frequency above the trip point (the F/V gain times
    /// the motor's rpm per volt).
    pub gain: Real,
}

impl SpeedConverter {
    /// A trip point `margin` (relative) above the highest free frequency.
    /// The seed gives no number for "slightly greater"; a margin of a few
    /// percent clears the cycle-to-cycle jitter of an uncoupled oscillator.
    pub fn above_free(free: &[Real], margin: Real, gain: Real) -> Self {
        let top = free.iter().copied().fold(Real::NEG_INFINITY, Real::max);
        Self {
            trip: top * (1.0 + margin),
            gain,
        }
    }

    /// The speed command for a measured heartbeat frequency: proportional to
    /// it above the trip point, 0 ("do nothing") at or below.
    pub fn speed(&self, omega: Real) -> Real {
        if omega.is_finite() && omega > self.trip {
            self.gain * omega
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn below_the_trip_point_the_command_is_do_nothing() {
        let c = SpeedConverter::above_free(&[1.04, 1.09, 1.13], 0.02, 10.0);
        assert_eq!(c.speed(1.13), 0.0);
        assert_eq!(c.speed(Real::NAN), 0.0);
        assert!((c.speed(1.3) - 13.0).abs() < 1e-12);
    }
}
