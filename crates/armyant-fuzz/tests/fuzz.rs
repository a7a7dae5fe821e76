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
