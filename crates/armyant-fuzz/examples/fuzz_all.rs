//! The long fuzz run (`bench/fuzz.sh`): N mutations per target, counts per
//! target, the first panic printed with its input (exit 1). An input past
//! the allocation or time bound aborts the process after writing itself to
//! `fuzz-finding.bin`.
//!
//! ```text
//! cargo run --release -p armyant-fuzz --example fuzz_all -- [N_PER_TARGET] [SEED] [TARGET]...
//! ```
//!
//! Without a TARGET every target runs; else only those named
//! (`scenario`, `override`, `rule-file`, `dcs-json`, `xcs-json`, `wire`,
//! `signed-body`).

use armyant_fuzz::{BoundedAlloc, Harness, MAX_ALLOCATION, Target};
use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[global_allocator]
static ALLOC: BoundedAlloc = BoundedAlloc;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(200_000);
    let seed: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1);
    let names: Vec<&str> = args.iter().skip(2).map(String::as_str).collect();
    if let Some(bad) = names
        .iter()
        .find(|n| !Target::ALL.iter().any(|t| t.name() == **n))
    {
        println!(
            "fuzz: no target `{bad}`; the targets are: {}",
            Target::ALL.map(Target::name).join(", ")
        );
        return ExitCode::from(2);
    }
    let targets: Vec<Target> = Target::ALL
        .into_iter()
        .filter(|t| names.is_empty() || names.contains(&t.name()))
        .collect();
    let repo = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let mut h = Harness::new(seed, repo);
    h.watchdog(Duration::from_secs(10));
    println!(
        "fuzz: {n} inputs per target, seed {seed}, single allocations <= {} MiB, <= 10 s an input",
        MAX_ALLOCATION >> 20
    );
    let mut total = 0;
    for target in targets {
        let t0 = Instant::now();
        match h.run(target, n) {
            Ok(c) => {
                total += c.inputs;
                println!(
                    "{:<11} inputs {:>9} accepted {:>8} rejected {:>9} panics 0  ({:.1} s)",
                    target.name(),
                    c.inputs,
                    c.accepted,
                    c.rejected,
                    t0.elapsed().as_secs_f64()
                );
            }
            Err(f) => {
                println!("{} PANICKED: {}", f.target.name(), f.message);
                println!("input: {:?}", String::from_utf8_lossy(&f.input));
                return ExitCode::from(1);
            }
        }
    }
    println!("fuzz: {total} inputs in all, no panic, no hang, no allocation over the bound");
    ExitCode::SUCCESS
}
