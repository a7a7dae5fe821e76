//! The anchors benchmark scene, timed in CPU seconds.
//!
//! ```text
//! cargo run --release -p armyant-sim --example anchors_scene -- N STEPS [SEED] [--shared-inputs]
//! ```
//!
//! With `--shared-inputs` the wheel speeds and the sonar noise are the
//! splitmix64 draws of [`AnchorsInputs::Shared`] and the motion is the
//! baseline's Euler step, so `bench/diffdrive_inputs.py` (the numpy baseline
//! driven by the same draws) does exactly the same work; both print a
//! `checksum end:` line to compare.
//!
//! Prints the t = 0 noise-free sonar checksum (same text as
//! `baselines/numpy_diffdrive.py`, to cross-check the scene) and the rate in
//! agent-steps (robot-steps: kinematics + collision rejection + 8 noisy sonar
//! rays) per CPU-second of this process, single-threaded.

use armyant_sim::scenes::{AnchorsInputs, AnchorsRun, SONAR_BEAMS};
use std::process::ExitCode;
use std::time::Instant;

/// CPU time (user + system) this process has used so far, in seconds.
fn cpu_seconds() -> f64 {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: getrusage writes a complete `rusage` into the pointer it is given;
    // the zeroed value is valid for the type, and RUSAGE_SELF is always accepted.
    let usage = unsafe {
        libc::getrusage(libc::RUSAGE_SELF, usage.as_mut_ptr());
        usage.assume_init()
    };
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(usage.ru_utime) + tv(usage.ru_stime)
}

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let shared = args.iter().any(|a| a == "--shared-inputs");
    args.retain(|a| a != "--shared-inputs");
    let parse = |i: usize, default: u64| -> Option<u64> {
        args.get(i).map_or(Some(default), |s| s.parse().ok())
    };
    let (Some(n), Some(steps), Some(seed)) = (parse(0, 100), parse(1, 1000), parse(2, 0)) else {
        eprintln!(
            "usage: anchors_scene [N] [STEPS] [SEED] [--shared-inputs]  (non-negative integers)"
        );
        return ExitCode::from(2);
    };
    let (n, steps) = (n as usize, steps as usize);
    let inputs = if shared {
        AnchorsInputs::Shared
    } else {
        AnchorsInputs::Native
    };
    let mut run = AnchorsRun::with_inputs(n, seed, inputs);
    println!("checksum t=0: {}", run.checksum());
    run.step(); // warm-up, as the baseline does
    let (w0, c0) = (Instant::now(), cpu_seconds());
    let mut rejected = 0usize;
    for _ in 0..steps {
        rejected += run.step();
    }
    let (wall, cpu) = (w0.elapsed().as_secs_f64(), cpu_seconds() - c0);
    let agent_steps = (n * steps) as f64;
    println!(
        "armyant f64 N={n} steps={steps}: wall {:.1} env-steps/s, {:.0} agent-steps/s | per CPU-second {:.0} agent-steps/s, {:.0} rays/s  (cpu/wall={:.2}, rejected={rejected})",
        steps as f64 / wall,
        agent_steps / wall,
        agent_steps / cpu,
        agent_steps * SONAR_BEAMS as f64 / cpu,
        cpu / wall,
    );
    println!("checksum end: {}", run.end_checksum());
    ExitCode::SUCCESS
}
