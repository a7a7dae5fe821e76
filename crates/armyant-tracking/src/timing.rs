//! The asynchronous timing model (SPEC §9, seed 002 §II, Figures 3, 4 and 6)
//! as a discrete-event simulation.
//!
//! Lines, in process order: the camera senses a frame every `s` into a
//! frame-grabber buffer; a DMA transfer copies the newest complete frame into
//! a free main-memory buffer (`transfer`); one CPU runs image processing `u`
//! (with its variation) and then display, one image at a time, oldest first.
//! A main-memory buffer is held from the start of its transfer until the
//! processing of its image ends ([`Release::AfterProcessing`], the reading
//! that reproduces the seed's Figure 6) or until its display ends
//! ([`Release::AfterDisplay`], the other reading of "the buffer in main memory
//! is released right after the occupancy map is available").
//!
//! Nothing here hard-codes the seed's waits: they come out of
//! [`simulate`] (see the tests, which check 39 ms, 5 / 16 / 27 ms and 151 ms).

/// How many buffers a stage has (SPEC §9: "single or double buffering").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Buffering {
    /// One buffer: a stage cannot refill it until its image has moved on
    /// (the seed's Figure 3: "s2 starts on the next sync after the end of u1").
    Single,
    /// Two buffers: one fills while the other is read (the seed's Figure 4).
    Double,
}

impl Buffering {
    /// The number of buffers.
    pub fn count(self) -> usize {
        match self {
            Buffering::Single => 1,
            Buffering::Double => 2,
        }
    }
}

/// When a main-memory buffer is given back.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Release {
    /// When processing of its image ends (the display works from the result,
    /// not the image). This reading gives the seed's 39 ms and 5 / 16 / 27 ms.
    AfterProcessing,
    /// When the display of its image ends: with the seed's numbers this
    /// reading gives a 25 ms main-memory wait, an 8 / 19 / 30 ms grabber
    /// cycle and λ = 140 ms — not the seed's figures.
    AfterDisplay,
}

/// The timing model's settings, in milliseconds.
#[derive(Debug, Clone, PartialEq)]
pub struct TimingParams {
    /// Sensing interval `s` (33 ms: NTSC at 30 Hz, seed §II-A).
    pub s: f64,
    /// Frame grabber → main memory over PCI (19 ms: image bytes over a
    /// 32-bit 33 MHz bus, seed §II-A).
    pub transfer: f64,
    /// Mean image-processing time `u` (30 ms, seed §II-A).
    pub u: f64,
    /// Half-width of the uniform variation of `u` ("varies with the content
    /// of the images"; 0 for the seed's Figure 6).
    pub u_jitter: f64,
    /// Display of the result (14 ms, seed §II-A).
    pub display: f64,
    /// Frame-grabber buffering.
    pub grabber: Buffering,
    /// Main-memory buffering.
    pub memory: Buffering,
    /// When a main-memory buffer is given back.
    pub release: Release,
}

impl TimingParams {
    /// The seed's workcell (SPEC §9): s = 33, transfer 19, u = 30 (no
    /// variation), display 14, double buffering, release after processing.
    pub fn seed_workcell() -> Self {
        TimingParams {
            s: 33.0,
            transfer: 19.0,
            u: 30.0,
            u_jitter: 0.0,
            display: 14.0,
            grabber: Buffering::Double,
            memory: Buffering::Double,
            release: Release::AfterProcessing,
        }
    }
}

/// The life of one processed image, times in ms from the first sync.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageTiming {
    /// The camera frame number (0-based; frames not processed are skipped).
    pub frame: usize,
    /// Sensing starts: the instant of reality the image shows.
    pub sensed: f64,
    /// The frame is complete in the frame grabber.
    pub grabbed: f64,
    /// The transfer to main memory starts.
    pub transfer_start: f64,
    /// The transfer ends.
    pub transfer_end: f64,
    /// Processing starts.
    pub processing_start: f64,
    /// Processing ends (the occupancy map / centroid is known).
    pub processing_end: f64,
    /// Display ends: the estimate is available (the seed counts display in λ).
    pub available: f64,
}

impl ImageTiming {
    /// Wait in the frame grabber (`grabbed` → transfer start).
    pub fn wait_grabber(&self) -> f64 {
        self.transfer_start - self.grabbed
    }
    /// Wait in main memory (transfer end → processing start).
    pub fn wait_main(&self) -> f64 {
        self.processing_start - self.transfer_end
    }
    /// Lag λ: reality → estimate available.
    pub fn lag(&self) -> f64 {
        self.available - self.sensed
    }
}

/// The simulated event time line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Timeline {
    /// Every processed image, in processing order.
    pub images: Vec<ImageTiming>,
    /// Frames sensed.
    pub frames: usize,
}

#[derive(Debug, Clone, Copy)]
struct Pending {
    frame: usize,
    sensed: f64,
    grabbed: f64,
    transfer_start: f64,
    transfer_end: f64,
}

/// Runs the timing model over `frames` camera frames (until `frames·s`;
/// images still in the pipeline then are left out). `draw_u()` gives each
/// image's processing time (call [`uniform_u`] or return a constant).
///
/// Events at the same instant are all applied before anything new starts, so
/// a buffer freed at `t` can be refilled at `t`.
pub fn simulate(p: &TimingParams, frames: usize, mut draw_u: impl FnMut() -> f64) -> Timeline {
    let grab_slots = p.grabber.count();
    let mem_slots = p.memory.count();
    // Frame grabber: the newest complete, untransferred frame
    // (index, sensed, grabbed) and how many frames are being read out.
    let mut complete: Option<(usize, f64, f64)> = None;
    let mut reading: usize = 0;
    // The camera: the frame it is sensing (index, start).
    let mut capturing: Option<(usize, f64)> = None;
    let mut next_sync_index = 0usize;
    // Bus, memory, CPU.
    let mut bus: Option<Pending> = None;
    let mut mem_used = 0usize;
    let mut queue: std::collections::VecDeque<Pending> = Default::default();
    // CPU: the image in hand and whether its processing has ended.
    let mut cpu: Option<(ImageTiming, bool)> = None;
    let mut images = Vec::new();
    let mut t;
    loop {
        // Next event time.
        let sync = (next_sync_index <= frames).then_some(next_sync_index as f64 * p.s);
        let bus_end = bus.map(|b| b.transfer_end);
        let cpu_next = cpu.map(|(im, released)| {
            if released {
                im.available
            } else {
                im.processing_end
            }
        });
        let next = [sync, bus_end, cpu_next]
            .into_iter()
            .flatten()
            .fold(f64::INFINITY, f64::min);
        if !next.is_finite() {
            break;
        }
        t = next;
        // The time line ends when the last frame has been sensed: what is
        // still in the pipeline then is not a steady-state image.
        if t > frames as f64 * p.s {
            break;
        }
        // Apply every event at `t`.
        if sync == Some(t) {
            if let Some((k, start)) = capturing.take() {
                // Only the newest complete frame waits: an older untransferred
                // one has been overwritten (the seed's skipped frames).
                complete = Some((k, start, t));
            }
            // Double buffering: the camera always has the other buffer to
            // fill (the seed's Figure 6 ignores a read/write clash). Single:
            // it waits for the sync after its buffer has been emptied.
            let free = grab_slots > 1 || (complete.is_none() && reading == 0);
            if next_sync_index < frames && free {
                capturing = Some((next_sync_index, t));
            }
            next_sync_index += 1;
        }
        if bus_end == Some(t)
            && let Some(b) = bus.take()
        {
            reading -= 1;
            queue.push_back(b);
        }
        if let Some((im, released)) = cpu {
            if !released && im.processing_end == t {
                if p.release == Release::AfterProcessing {
                    mem_used -= 1;
                }
                cpu = Some((im, true));
            }
            if let Some((im, true)) = cpu
                && im.available == t
            {
                if p.release == Release::AfterDisplay {
                    mem_used -= 1;
                }
                images.push(im);
                cpu = None;
            }
        }
        // Start what can start.
        if bus.is_none()
            && mem_used < mem_slots
            && let Some((frame, sensed, grabbed)) = complete.take()
        {
            reading += 1;
            mem_used += 1;
            bus = Some(Pending {
                frame,
                sensed,
                grabbed,
                transfer_start: t,
                transfer_end: t + p.transfer,
            });
        }
        if cpu.is_none()
            && let Some(b) = queue.pop_front()
        {
            let u = draw_u().max(0.0);
            let im = ImageTiming {
                frame: b.frame,
                sensed: b.sensed,
                grabbed: b.grabbed,
                transfer_start: b.transfer_start,
                transfer_end: b.transfer_end,
                processing_start: t,
                processing_end: t + u,
                available: t + u + p.display,
            };
            cpu = Some((im, false));
        }
    }
    Timeline { images, frames }
}

/// A processing-time sampler: uniform in `u ± u_jitter`, never negative.
pub fn uniform_u<R: rand::Rng>(p: &TimingParams, rng: &mut R) -> impl FnMut() -> f64 {
    let (u, j) = (p.u, p.u_jitter);
    move || {
        if j > 0.0 {
            (u + rng.random_range(-j..=j)).max(0.0)
        } else {
            u
        }
    }
}

/// Steady-state figures of a time line.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyState {
    /// Images before the waits settle into their repeating pattern (the
    /// seed: "constant (39 ms) after 4 iterations").
    pub warmup: usize,
    /// Length of the repeating pattern in images (the seed: 3), 0 if none.
    pub period: usize,
    /// Mean main-memory wait over whole periods after the warm-up.
    pub wait_main: f64,
    /// Mean frame-grabber wait over whole periods after the warm-up.
    pub wait_grabber: f64,
    /// The frame-grabber waits of one period (the seed: 5, 16, 27).
    pub grabber_cycle: Vec<f64>,
    /// Mean lag λ over whole periods after the warm-up.
    pub lag: f64,
    /// Mean processing time over the same images.
    pub u: f64,
    /// Images processed per frame sensed (the seed: 3 per 4).
    pub images_per_frame: f64,
}

const TOL: f64 = 1e-9;

/// Finds the repeating pattern at the end of `t` and averages over it.
///
/// The period is the smallest `p ≤ 12` for which the last `3p` images repeat
/// (waits within 1e-9 ms); the warm-up is the first image from which the
/// pattern holds to the end. With processing jitter there is no exact
/// pattern: then `period = 0` and the means cover every image after the
/// first `fallback_warmup`.
pub fn steady_state(t: &Timeline, fallback_warmup: usize) -> Option<SteadyState> {
    let n = t.images.len();
    if n == 0 {
        return None;
    }
    let key = |i: usize| (t.images[i].wait_main(), t.images[i].wait_grabber());
    let same = |a: usize, b: usize| {
        let (x, y) = (key(a), key(b));
        (x.0 - y.0).abs() < TOL && (x.1 - y.1).abs() < TOL
    };
    let period = (1..=12).find(|&p| n >= 4 * p && (n - 3 * p..n).all(|i| same(i, i - p)));
    let (warmup, period, used): (usize, usize, Vec<usize>) = match period {
        Some(p) => {
            let mut w = n - 3 * p;
            while w >= 1 && w - 1 + p < n && same(w - 1, w - 1 + p) {
                w -= 1;
            }
            let whole = (n - w) / p * p;
            // Whole periods ending at the last image.
            (w, p, (n - whole..n).collect())
        }
        None => {
            let w = fallback_warmup.min(n - 1);
            (w, 0, (w..n).collect())
        }
    };
    let mean = |f: &dyn Fn(&ImageTiming) -> f64| {
        used.iter().map(|&i| f(&t.images[i])).sum::<f64>() / used.len() as f64
    };
    let grabber_cycle = if period > 0 {
        let mut c: Vec<f64> = (n - period..n)
            .map(|i| t.images[i].wait_grabber())
            .collect();
        c.sort_by(f64::total_cmp);
        c
    } else {
        Vec::new()
    };
    // Images per frame: over whole periods, or over the averaged images.
    let span = if period > 0 { period } else { used.len() - 1 };
    let advanced = t.images[n - 1].frame - t.images[n - 1 - span.min(n - 1)].frame;
    let images_per_frame = if advanced > 0 {
        span as f64 / advanced as f64
    } else {
        1.0
    };
    Some(SteadyState {
        warmup,
        period,
        wait_main: mean(&|im| im.wait_main()),
        wait_grabber: mean(&|im| im.wait_grabber()),
        grabber_cycle,
        lag: mean(&|im| im.lag()),
        u: mean(&|im| im.processing_end - im.processing_start),
        images_per_frame,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seed(frames: usize) -> Timeline {
        let p = TimingParams::seed_workcell();
        simulate(&p, frames, || p.u)
    }

    #[test]
    fn processing_starts_at_the_seeds_figure_6_times() {
        let t = seed(16);
        let starts: Vec<f64> = t.images.iter().map(|i| i.transfer_end).take(10).collect();
        // Figure 6's "Image (30 ms)" row: 52, 85, 118, 151, 189, 233, 277, ...
        assert_eq!(
            starts,
            vec![
                52.0, 85.0, 118.0, 151.0, 189.0, 233.0, 277.0, 321.0, 365.0, 409.0
            ]
        );
        // The Display row: starts 82, 126, 170, ... and ends 96, 140, 184, ...
        let ends: Vec<f64> = t.images.iter().map(|i| i.processing_end).take(8).collect();
        assert_eq!(
            ends,
            vec![82.0, 126.0, 170.0, 214.0, 258.0, 302.0, 346.0, 390.0]
        );
        let displays: Vec<f64> = t.images.iter().map(|i| i.available).take(8).collect();
        assert_eq!(
            displays,
            vec![96.0, 140.0, 184.0, 228.0, 272.0, 316.0, 360.0, 404.0]
        );
    }

    #[test]
    fn the_seed_workcell_settles_to_39_ms_and_a_5_16_27_cycle_after_4_images() {
        let ss = steady_state(&seed(60), 4).unwrap();
        assert_eq!(ss.warmup, 4);
        assert_eq!(ss.period, 3);
        assert!((ss.wait_main - 39.0).abs() < 1e-9);
        assert_eq!(ss.grabber_cycle, vec![5.0, 16.0, 27.0]);
        assert!((ss.wait_grabber - 16.0).abs() < 1e-9);
        assert!((ss.lag - 151.0).abs() < 1e-9, "lag {}", ss.lag);
        assert!((ss.images_per_frame - 0.75).abs() < 1e-12);
    }

    #[test]
    fn releasing_memory_after_display_gives_the_other_reading() {
        let p = TimingParams {
            release: Release::AfterDisplay,
            ..TimingParams::seed_workcell()
        };
        let ss = steady_state(&simulate(&p, 60, || p.u), 4).unwrap();
        assert!((ss.wait_main - 25.0).abs() < 1e-9, "{}", ss.wait_main);
        assert_eq!(ss.grabber_cycle, vec![8.0, 19.0, 30.0]);
        assert!((ss.lag - 140.0).abs() < 1e-9, "{}", ss.lag);
    }

    #[test]
    fn single_buffering_processes_fewer_images_with_less_waiting() {
        let p = TimingParams {
            grabber: Buffering::Single,
            memory: Buffering::Single,
            ..TimingParams::seed_workcell()
        };
        let single = steady_state(&simulate(&p, 60, || p.u), 4).unwrap();
        let double = steady_state(&seed(60), 4).unwrap();
        assert!(single.images_per_frame < double.images_per_frame);
        assert!(single.lag < double.lag);
    }

    #[test]
    fn a_fast_pipeline_processes_every_frame_without_waiting() {
        let p = TimingParams {
            u: 10.0,
            display: 5.0,
            ..TimingParams::seed_workcell()
        };
        let ss = steady_state(&simulate(&p, 30, || p.u), 2).unwrap();
        assert_eq!(ss.wait_main, 0.0);
        assert_eq!(ss.wait_grabber, 0.0);
        assert!((ss.lag - (33.0 + 19.0 + 10.0 + 5.0)).abs() < 1e-9);
        assert!((ss.images_per_frame - 1.0).abs() < 1e-9);
    }
}
