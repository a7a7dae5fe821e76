//! Layers, fixed priorities, suppression and inhibition with hold times, and
//! the trace of which layer was in control.

use armyant_core::Real;
use serde::{Deserialize, Serialize};

/// An actuator command: steering angle (rad, + = left) and speed (m/s,
/// negative backs up).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Command {
    /// Steering angle (rad).
    pub steer: Real,
    /// Speed (m/s).
    pub speed: Real,
}

/// What one behaviour outputs on a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Output {
    /// Suppression: replaces every lower layer's command (BOB's obstacle
    /// avoidance, the bumper back-up).
    Absolute(Command),
    /// Adds to the steering of the command from below (CALVIN's "steering
    /// delta"); optionally caps the speed.
    Delta {
        /// Added to the steering angle (rad).
        steer: Real,
        /// If set, the speed is limited to this (m/s).
        max_speed: Option<Real>,
    },
    /// Inhibition: blocks the lower layers' command without giving one —
    /// the vehicle stops (steering held at 0).
    Inhibit,
}

/// A behaviour module: reads the shared senses and maybe speaks.
pub trait Behaviour<S>: Send {
    /// A short name for traces and plots.
    fn name(&self) -> &str;
    /// This step's output, or `None` when the behaviour has nothing to say.
    fn act(&mut self, senses: &S) -> Option<Output>;
}

/// A behaviour with its hold time: once it speaks it keeps its last output
/// for `hold` further steps even if it falls silent (the back-up manoeuvre
/// lasts longer than the bumper press).
pub struct Layer<S> {
    behaviour: Box<dyn Behaviour<S>>,
    hold: u32,
    held: Option<(Output, u32)>,
}

impl<S> Layer<S> {
    /// A layer around `behaviour` with `hold` extra steps of persistence.
    pub fn new(behaviour: Box<dyn Behaviour<S>>, hold: u32) -> Self {
        Self {
            behaviour,
            hold,
            held: None,
        }
    }

    /// The behaviour's name.
    pub fn name(&self) -> &str {
        self.behaviour.name()
    }

    fn step(&mut self, senses: &S) -> Option<Output> {
        match self.behaviour.act(senses) {
            Some(o) => {
                self.held = Some((o, self.hold));
                Some(o)
            }
            None => match self.held.take() {
                Some((o, left)) if left > 0 => {
                    self.held = Some((o, left - 1));
                    Some(o)
                }
                _ => None,
            },
        }
    }
}

/// Which layer was in control on one step: the highest layer whose output
/// reached the actuators (an absolute command, a delta on top of one, or an
/// inhibition), or `None` when nothing spoke.
pub type Control = Option<usize>;

/// A subsumption network: layers listed lowest priority first.
pub struct Network<S> {
    layers: Vec<Layer<S>>,
    trace: Vec<Control>,
    keep_trace: bool,
}

impl<S> Network<S> {
    /// A network from layers, lowest priority first.
    pub fn new(layers: Vec<Layer<S>>) -> Self {
        Self {
            layers,
            trace: Vec::new(),
            keep_trace: true,
        }
    }

    /// Stops recording the trace (long runs that do not plot it).
    pub fn without_trace(mut self) -> Self {
        self.keep_trace = false;
        self
    }

    /// Layer names, lowest first.
    pub fn layer_names(&self) -> Vec<String> {
        self.layers.iter().map(|l| l.name().to_string()).collect()
    }

    /// The layer in control at each step so far.
    pub fn trace(&self) -> &[Control] {
        &self.trace
    }

    /// Steps every layer (all run in parallel, as in the seed) and arbitrates:
    /// going up the priorities, an absolute output suppresses what is below,
    /// a delta modifies it, an inhibition blocks it. Returns the command (a
    /// stop when nothing spoke) and the layer in control.
    pub fn step(&mut self, senses: &S) -> (Command, Control) {
        let mut cmd: Option<Command> = None;
        let mut control: Control = None;
        for (i, layer) in self.layers.iter_mut().enumerate() {
            match layer.step(senses) {
                Some(Output::Absolute(c)) => {
                    cmd = Some(c);
                    control = Some(i);
                }
                Some(Output::Delta { steer, max_speed }) => {
                    if let Some(c) = cmd.as_mut() {
                        c.steer += steer;
                        if let Some(m) = max_speed {
                            c.speed = c.speed.min(m);
                        }
                        control = Some(i);
                    }
                }
                Some(Output::Inhibit) => {
                    cmd = None;
                    control = Some(i);
                }
                None => {}
            }
        }
        if self.keep_trace {
            self.trace.push(control);
        }
        (cmd.unwrap_or_default(), control)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A behaviour that plays back a script, one output per step.
    struct Script(&'static str, Vec<Option<Output>>, usize);
    impl Behaviour<()> for Script {
        fn name(&self) -> &str {
            self.0
        }
        fn act(&mut self, _: &()) -> Option<Output> {
            let o = self.1.get(self.2).copied().flatten();
            self.2 += 1;
            o
        }
    }

    fn abs(steer: Real) -> Option<Output> {
        Some(Output::Absolute(Command { steer, speed: 1.0 }))
    }

    #[test]
    fn a_higher_absolute_output_suppresses_a_lower_one() {
        let mut n = Network::new(vec![
            Layer::new(Box::new(Script("low", vec![abs(0.1); 2], 0)), 0),
            Layer::new(Box::new(Script("high", vec![None, abs(-0.3)], 0)), 0),
        ]);
        assert_eq!(n.step(&()).0.steer, 0.1);
        assert_eq!(
            n.step(&()),
            (
                Command {
                    steer: -0.3,
                    speed: 1.0
                },
                Some(1)
            )
        );
        assert_eq!(n.trace(), &[Some(0), Some(1)]);
    }

    #[test]
    fn a_delta_is_added_to_the_command_from_below_and_caps_speed() {
        let mut n = Network::new(vec![
            Layer::new(Box::new(Script("path", vec![abs(0.1)], 0)), 0),
            Layer::new(
                Box::new(Script(
                    "avoid",
                    vec![Some(Output::Delta {
                        steer: 0.2,
                        max_speed: Some(0.5),
                    })],
                    0,
                )),
                0,
            ),
        ]);
        let (c, who) = n.step(&());
        assert!((c.steer - 0.3).abs() < 1e-12 && c.speed == 0.5 && who == Some(1));
    }

    #[test]
    fn a_delta_with_nothing_below_does_not_take_control() {
        let mut n = Network::new(vec![
            Layer::new(Box::new(Script("path", vec![None], 0)), 0),
            Layer::new(
                Box::new(Script(
                    "avoid",
                    vec![Some(Output::Delta {
                        steer: 0.2,
                        max_speed: None,
                    })],
                    0,
                )),
                0,
            ),
        ]);
        assert_eq!(n.step(&()), (Command::default(), None));
    }

    #[test]
    fn inhibition_stops_the_vehicle_and_is_itself_suppressed_from_above() {
        let mut n = Network::new(vec![
            Layer::new(Box::new(Script("path", vec![abs(0.1); 2], 0)), 0),
            Layer::new(
                Box::new(Script("block", vec![Some(Output::Inhibit); 2], 0)),
                0,
            ),
            Layer::new(Box::new(Script("bump", vec![None, abs(0.5)], 0)), 0),
        ]);
        assert_eq!(n.step(&()), (Command::default(), Some(1)));
        assert_eq!(n.step(&()).1, Some(2));
    }

    #[test]
    fn a_hold_time_keeps_a_layer_in_control_after_it_falls_silent() {
        let mut n = Network::new(vec![
            Layer::new(Box::new(Script("path", vec![abs(0.0); 5], 0)), 0),
            Layer::new(Box::new(Script("bump", vec![abs(1.0)], 0)), 2),
        ]);
        let who: Vec<Control> = (0..5).map(|_| n.step(&()).1).collect();
        assert_eq!(who, vec![Some(1), Some(1), Some(1), Some(0), Some(0)]);
    }
}
