//! The short fuzz run of CI: every target, a bounded number of mutations
//! (the long run is `bench/fuzz.sh`), under the allocation bound.

use armyant_fuzz::{BoundedAlloc, Harness, Target};
use std::path::Path;
use std::time::Duration;

#[global_allocator]
static ALLOC: BoundedAlloc = BoundedAlloc;

#[test]
fn every_parser_and_decoder_answers_mutated_input_with_ok_or_an_error() {
    let repo = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let mut h = Harness::new(20_261_223, repo);
    h.watchdog(Duration::from_secs(30));
    for target in Target::ALL {
        // Scenario loads are the slow ones in a debug build.
        let n = match target {
            Target::Scenario | Target::Override => 1_500,
            _ => 5_000,
        };
        let c = h.run(target, n).unwrap_or_else(|f| {
            panic!(
                "{} panicked: {}\ninput: {:?}",
                f.target.name(),
                f.message,
                String::from_utf8_lossy(&f.input)
            )
        });
        assert_eq!(c.inputs, n);
        // The corpus entries are valid, and most mutations are not: both
        // paths were taken.
        assert!(c.accepted > 0 && c.rejected > 0, "{}: {c:?}", target.name());
    }
}

#[test]
fn mutated_bodies_signed_with_the_key_reach_the_body_decoder_and_an_agent() {
    let repo = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let mut h = Harness::new(7, repo);
    let n = 4_000;
    // The target panics if a signed frame is dropped for any reason but
    // its body (or size): every input passed authentication.
    let c = h
        .run(Target::SignedBody, n)
        .unwrap_or_else(|f| panic!("{}: {:?}", f.message, f.input));
    let corpus = armyant_fuzz::corpus(Target::SignedBody, repo).len() as u64;
    // Mutants, not only the corpus, decode and run an agent cycle, far
    // more often than mutated whole frames (whose MAC fails).
    let wire = h.run(Target::Wire, n).unwrap();
    let wire_corpus = armyant_fuzz::corpus(Target::Wire, repo).len() as u64;
    let (signed_mutants, wire_mutants) = (c.accepted - corpus, wire.accepted - wire_corpus);
    assert!(
        signed_mutants > n / 100 && signed_mutants > 5 * wire_mutants,
        "signed {c:?}, wire {wire:?}"
    );
}
