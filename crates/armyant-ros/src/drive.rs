//! The control loop of `armyant robot`, shared by every controller: a
//! [`Control`] turns each new reading (a `LaserScan` with the newest
//! `Odometry`, or one `Range` per sonar, with one `Image` per camera) into
//! a `Twist`.
//!
//! Safety: no valid reading (or odometry) for the stale time publishes a
//! zero `Twist`; so does a message that does not decode; the loop's end
//! (Ctrl-C, `steps`, idle) publishes a zero `Twist`. Nothing is printed:
//! what happens is reported as [`Event`]s and the [`Summary`].

use crate::msg::{Image, LaserScan, Odometry, Range, RosMessage, Time, Twist};
use crate::node::{NodeError, NodeOptions, Received, RosNode, RosPublisher, RosSubscriber};
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// One reading handed to a [`Control`].
#[derive(Debug)]
pub struct Reading<'a> {
    /// Header stamp of the scan (or of the first sonar's `Range`).
    pub stamp: Time,
    /// The scan, when reading a `LaserScan`.
    pub scan: Option<&'a LaserScan>,
    /// The newest odometry, when subscribed to it.
    pub odometry: Option<&'a Odometry>,
    /// One `Range` per sonar, in topic order, when reading `Range`s.
    pub ranges: &'a [Range],
    /// One `Image` per camera, in topic order, when reading images (each
    /// has passed [`Image::gray8`]).
    pub images: &'a [Image],
}

/// A controller the loop drives.
pub trait Control {
    /// The trace's own columns, between `step,stamp` and
    /// `linear_x,angular_z,latency_us`, comma-separated.
    const TRACE_COLUMNS: &'static str;
    /// The command for one reading.
    fn decide(&mut self, reading: &Reading<'_>) -> Twist;
    /// The trace's own cells of the last decision (as [`Control::TRACE_COLUMNS`]).
    fn trace_fields(&self) -> String;
}

/// The trace's header line (without the newline) for `columns`.
pub fn trace_header(columns: &str) -> String {
    format!("step,stamp,{columns},linear_x,angular_z,latency_us")
}

/// What the loop subscribes to and how it paces itself.
#[derive(Debug, Clone)]
pub struct DriveOptions {
    /// Velocity command topic.
    pub cmd_topic: String,
    /// Laser scan topic (unused when `range_topics` is set).
    pub scan_topic: String,
    /// Odometry topic; `None`: no odometry (a decision needs none).
    pub odom_topic: Option<String>,
    /// One `Range` topic per sonar instead of the laser scan.
    pub range_topics: Option<Vec<String>>,
    /// One `Image` topic per camera (no laser scan then): a reading is a
    /// complete set of the images and the ranges, all of one stamp in
    /// lock-step, all arrived within the stale time in real time.
    pub image_topics: Vec<String>,
    /// No valid reading (or odometry) for this long (ms) stops the robot.
    pub stale_ms: u64,
    /// At most one decision per period (unless `lockstep`).
    pub period: Duration,
    /// Decide on every new reading (by header stamp) however fast they
    /// come, and send no zero `Twist` at start.
    pub lockstep: bool,
    /// Stop after this many decisions.
    pub steps: Option<u64>,
    /// Stop when nothing at all has arrived for this long.
    pub idle_exit: Option<Duration>,
    /// An undecodable message counts as no reading this turn (the stale
    /// and idle checks run) instead of starting the next turn at once.
    pub undecodable_is_silence: bool,
}

/// What happened, for the caller to report.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// A `LaserScan` did not decode (zero `Twist` sent).
    UndecodableScan(String),
    /// A sonar's `Range` (numbered from 1) did not decode (zero `Twist` sent).
    UndecodableRange {
        /// The sonar, from 1.
        sonar: usize,
        /// Why.
        error: String,
    },
    /// A camera's `Image` (numbered from 1) did not decode, or holds no
    /// brightness armyant can read (zero `Twist` sent).
    UndecodableImage {
        /// The camera, from 1.
        camera: usize,
        /// Why.
        error: String,
    },
    /// An `Odometry` did not decode (zero `Twist` sent).
    UndecodableOdometry(String),
    /// An `Odometry` with a non-finite pose (zero `Twist` sent).
    NonFiniteOdometry,
    /// No valid reading for the stale time: stopping (zero `Twist` sent next).
    StaleInput,
    /// No odometry for the stale time: stopping (zero `Twist` sent next).
    StaleOdometry,
    /// Decisions again after a stop.
    Resumed,
    /// Readings arrive but no odometry yet (reported once).
    WaitingForOdometry,
    /// Nothing arrived for this long: the loop ends.
    IdleExit(Duration),
}

/// Why the loop ended early.
#[derive(Debug, thiserror::Error)]
pub enum DriveError {
    /// Opening the node failed.
    #[error(transparent)]
    Open(NodeError),
    /// A topic could not be declared (a bad name).
    #[error(transparent)]
    Topic(NodeError),
    /// Publishing or receiving failed.
    #[error(transparent)]
    Node(#[from] NodeError),
    /// Writing the trace failed.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

/// Counts of a finished loop.
#[derive(Debug, Default)]
pub struct Summary {
    /// Decisions taken (Twists published).
    pub decisions: u64,
    /// Scans decoded.
    pub scans: u64,
    /// `Range` messages decoded.
    pub ranges: u64,
    /// Valid odometry messages.
    pub odometry: u64,
    /// Undecodable scans.
    pub bad_scans: u64,
    /// Undecodable `Range`s.
    pub bad_ranges: u64,
    /// `Image` messages decoded.
    pub images: u64,
    /// Undecodable or unreadable `Image`s.
    pub bad_images: u64,
    /// `Image`s dropped from full queues.
    pub dropped_images: u64,
    /// Undecodable or non-finite odometry.
    pub bad_odometry: u64,
    /// Lock-step readings skipped for repeating the last stamp.
    pub duplicates: u64,
    /// Stops for stale input or odometry.
    pub stale_stops: u64,
    /// Each decision's latency (µs) from the reading's arrival, sorted.
    pub latencies_us: Vec<u64>,
    /// Scans dropped from a full queue.
    pub dropped_scans: u64,
    /// Odometry dropped from a full queue.
    pub dropped_odometry: u64,
    /// `Range`s dropped from full queues.
    pub dropped_ranges: u64,
    /// The stop flag was set.
    pub interrupted: bool,
    /// Receiving failed and ended the loop (after the final zero `Twist`).
    pub error: Option<NodeError>,
}

/// An open node with the loop's publisher and subscribers.
pub struct Drive {
    _node: RosNode,
    cmd: RosPublisher<Twist>,
    scans: Option<RosSubscriber>,
    odoms: Option<RosSubscriber>,
    ranges: Vec<RosSubscriber>,
    images: Vec<RosSubscriber>,
    opts: DriveOptions,
}

impl std::fmt::Debug for Drive {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Drive")
            .field("cmd", &self.cmd.key())
            .field("opts", &self.opts)
            .finish_non_exhaustive()
    }
}

impl Drive {
    /// Opens the node, then the `Twist` publisher and the subscribers.
    pub fn open(node: &NodeOptions, opts: DriveOptions) -> Result<Drive, DriveError> {
        let mut node = RosNode::open(node).map_err(DriveError::Open)?;
        let cmd = node
            .publisher::<Twist>(&opts.cmd_topic)
            .map_err(DriveError::Topic)?;
        let scans = match (&opts.range_topics, opts.image_topics.is_empty()) {
            (Some(_), _) | (_, false) => None,
            (None, true) => Some(
                node.subscriber::<LaserScan>(&opts.scan_topic, 64)
                    .map_err(DriveError::Topic)?,
            ),
        };
        let odoms = match &opts.odom_topic {
            Some(t) => Some(
                node.subscriber::<Odometry>(t, 256)
                    .map_err(DriveError::Topic)?,
            ),
            None => None,
        };
        let mut ranges = Vec::new();
        for t in opts.range_topics.iter().flatten() {
            ranges.push(node.subscriber::<Range>(t, 64).map_err(DriveError::Topic)?);
        }
        let mut images = Vec::new();
        for t in &opts.image_topics {
            images.push(node.subscriber::<Image>(t, 64).map_err(DriveError::Topic)?);
        }
        Ok(Drive {
            _node: node,
            cmd,
            scans,
            odoms,
            ranges,
            images,
            opts,
        })
    }

    /// The `Twist` key.
    pub fn cmd_key(&self) -> &str {
        self.cmd.key()
    }

    /// The `LaserScan` key, when reading scans.
    pub fn scan_key(&self) -> Option<&str> {
        self.scans.as_ref().map(|s| s.key())
    }

    /// The `Image` keys, in camera order.
    pub fn image_keys(&self) -> Vec<&str> {
        self.images.iter().map(|s| s.key()).collect()
    }

    /// The `Range` keys, in sonar order.
    pub fn range_keys(&self) -> Vec<&str> {
        self.ranges.iter().map(|s| s.key()).collect()
    }

    /// The `Odometry` key, when subscribed.
    pub fn odom_key(&self) -> Option<&str> {
        self.odoms.as_ref().map(|s| s.key())
    }

    /// Runs the loop until `stop`, `steps` or the idle time; the robot is
    /// left with a zero `Twist`. Rows go to `trace` (its header is the
    /// caller's, see [`trace_header`]).
    pub fn run<C: Control + ?Sized>(
        &mut self,
        control: &mut C,
        mut trace: Option<&mut dyn Write>,
        stop: &AtomicBool,
        mut on: impl FnMut(Event),
    ) -> Result<Summary, DriveError> {
        let zero = Twist::default();
        let o = self.opts.clone();
        if !o.lockstep {
            self.cmd.publish(&zero)?;
        }
        let stale = Duration::from_millis(o.stale_ms.max(1));
        let mut s = Summary::default();
        let mut odom: Option<Odometry> = None;
        let mut sonars: Vec<Option<(Range, Instant)>> = vec![None; self.ranges.len()];
        let mut frames: Vec<Option<(Image, Instant)>> = vec![None; self.images.len()];
        let mut last_input = Instant::now();
        let mut last_odom = Instant::now();
        let mut last_any = Instant::now();
        let mut last_decision: Option<Instant> = None;
        let mut last_stamp: Option<Time> = None;
        let mut stopped = true;
        let mut waiting_said = false;
        let mut last_zero = Instant::now();
        while !stop.load(Ordering::SeqCst) {
            if o.steps.is_some_and(|n| s.decisions >= n) {
                break;
            }
            let got: Option<Received> = match &self.scans {
                Some(sub) => match sub.recv_timeout(Duration::from_millis(20)) {
                    Ok(g) => g,
                    Err(e) => {
                        s.error = Some(e);
                        break;
                    }
                },
                None => None,
            };
            if let Some(odoms) = &self.odoms {
                for r in odoms.drain()? {
                    last_any = r.at;
                    match Odometry::decode(&r.payload) {
                        Ok(m) if m.pose_is_finite() => {
                            s.odometry += 1;
                            odom = Some(m);
                            last_odom = r.at;
                        }
                        Ok(_) => {
                            s.bad_odometry += 1;
                            on(Event::NonFiniteOdometry);
                            self.cmd.publish(&zero)?;
                            stopped = true;
                        }
                        Err(e) => {
                            s.bad_odometry += 1;
                            on(Event::UndecodableOdometry(e.to_string()));
                            self.cmd.publish(&zero)?;
                            stopped = true;
                        }
                    }
                }
            }
            // One reading: (stamp, arrival of its newest part).
            let mut reading: Option<(Time, Instant)> = None;
            let mut parts: Vec<Range> = Vec::new();
            let mut pictures: Vec<Image> = Vec::new();
            if !self.ranges.is_empty() || !self.images.is_empty() {
                let mut fresh = false;
                for (i, sub) in self.images.iter().enumerate() {
                    for r in sub.drain()? {
                        last_any = r.at;
                        let m = Image::decode(&r.payload)
                            .map_err(|e| e.to_string())
                            .and_then(|m| m.gray8().map(|_| m).map_err(|e| e.to_string()));
                        match m {
                            Ok(m) => {
                                s.images += 1;
                                frames[i] = Some((m, r.at));
                                fresh = true;
                            }
                            Err(error) => {
                                s.bad_images += 1;
                                on(Event::UndecodableImage {
                                    camera: i + 1,
                                    error,
                                });
                                frames[i] = None;
                                self.cmd.publish(&zero)?;
                                stopped = true;
                            }
                        }
                    }
                }
                for (i, sub) in self.ranges.iter().enumerate() {
                    for r in sub.drain()? {
                        last_any = r.at;
                        match Range::decode(&r.payload) {
                            Ok(m) => {
                                s.ranges += 1;
                                sonars[i] = Some((m, r.at));
                                fresh = true;
                            }
                            Err(e) => {
                                s.bad_ranges += 1;
                                on(Event::UndecodableRange {
                                    sonar: i + 1,
                                    error: e.to_string(),
                                });
                                self.cmd.publish(&zero)?;
                                stopped = true;
                            }
                        }
                    }
                }
                if !fresh {
                    std::thread::sleep(Duration::from_millis(2));
                }
                if fresh && sonars.iter().all(Option::is_some) && frames.iter().all(Option::is_some)
                {
                    let all: Vec<&(Range, Instant)> = sonars.iter().flatten().collect();
                    let cams: Vec<&(Image, Instant)> = frames.iter().flatten().collect();
                    // (stamp, arrival) of every part, the cameras first.
                    let times: Vec<(Time, Instant)> = cams
                        .iter()
                        .map(|p| (p.0.header.stamp, p.1))
                        .chain(all.iter().map(|p| (p.0.header.stamp, p.1)))
                        .collect();
                    let stamp = times[0].0;
                    let newest = times.iter().map(|p| p.1).max().unwrap_or_else(Instant::now);
                    let oldest = times.iter().map(|p| p.1).min().unwrap_or_else(Instant::now);
                    let same = times.iter().all(|p| p.0 == stamp);
                    // Lock-step: a complete set of one step; real time: all fresh.
                    let complete = if o.lockstep {
                        same
                    } else {
                        newest.duration_since(oldest) <= stale
                    };
                    if complete {
                        parts = all.iter().map(|p| p.0.clone()).collect();
                        pictures = cams.iter().map(|p| p.0.clone()).collect();
                        reading = Some((stamp, newest));
                    }
                }
            }
            let mut scan: Option<LaserScan> = None;
            if let Some(r) = got {
                last_any = r.at;
                match LaserScan::decode(&r.payload) {
                    Ok(m) => {
                        s.scans += 1;
                        reading = Some((m.header.stamp, r.at));
                        scan = Some(m);
                    }
                    Err(e) => {
                        s.bad_scans += 1;
                        on(Event::UndecodableScan(e.to_string()));
                        self.cmd.publish(&zero)?;
                        stopped = true;
                        if !o.undecodable_is_silence {
                            continue;
                        }
                    }
                }
            }
            let now = Instant::now();
            let Some((stamp, at)) = reading else {
                if now.duration_since(last_input) > stale {
                    if !stopped {
                        s.stale_stops += 1;
                        on(Event::StaleInput);
                        stopped = true;
                        self.cmd.publish(&zero)?;
                        last_zero = now;
                    } else if now.duration_since(last_zero) > Duration::from_secs(1) {
                        self.cmd.publish(&zero)?;
                        last_zero = now;
                    }
                }
                if let Some(d) = o.idle_exit
                    && now.duration_since(last_any) > d
                {
                    on(Event::IdleExit(d));
                    break;
                }
                continue;
            };
            if o.lockstep && last_stamp == Some(stamp) {
                s.duplicates += 1;
                continue;
            }
            last_input = at;
            let odometry = match (&self.odoms, &odom) {
                (None, _) => None,
                (Some(_), Some(m)) => Some(m),
                (Some(_), None) => {
                    if !waiting_said {
                        on(Event::WaitingForOdometry);
                        waiting_said = true;
                    }
                    continue;
                }
            };
            if !o.lockstep && last_decision.is_some_and(|t| at.duration_since(t) < o.period) {
                continue;
            }
            if self.odoms.is_some() && at.saturating_duration_since(last_odom) > stale {
                if !stopped {
                    s.stale_stops += 1;
                    on(Event::StaleOdometry);
                    stopped = true;
                    self.cmd.publish(&zero)?;
                }
                continue;
            }
            if stopped && s.decisions > 0 {
                on(Event::Resumed);
            }
            stopped = false;
            let twist = control.decide(&Reading {
                stamp,
                scan: scan.as_ref(),
                odometry,
                ranges: &parts,
                images: &pictures,
            });
            self.cmd.publish(&twist)?;
            let latency = at.elapsed().as_micros() as u64;
            s.latencies_us.push(latency);
            last_decision = Some(at);
            last_stamp = Some(stamp);
            if let Some(f) = trace.as_mut() {
                writeln!(
                    f,
                    "{},{},{},{},{},{}",
                    s.decisions,
                    stamp.as_secs_f64(),
                    control.trace_fields(),
                    twist.linear.x,
                    twist.angular.z,
                    latency
                )?;
            }
            s.decisions += 1;
        }
        // Whatever ended the loop, the robot is left standing still.
        let _ = self.cmd.publish(&zero);
        std::thread::sleep(Duration::from_millis(100));
        if let Some(f) = trace.as_mut() {
            f.flush()?;
        }
        s.latencies_us.sort_unstable();
        s.dropped_scans = self.scans.iter().map(|r| r.dropped()).sum();
        s.dropped_odometry = self.odoms.iter().map(|r| r.dropped()).sum();
        s.dropped_ranges = self.ranges.iter().map(|r| r.dropped()).sum();
        s.dropped_images = self.images.iter().map(|r| r.dropped()).sum();
        s.interrupted = stop.load(Ordering::SeqCst);
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trace_header_frames_the_columns() {
        assert_eq!(
            trace_header("a,b"),
            "step,stamp,a,b,linear_x,angular_z,latency_us"
        );
    }
}
