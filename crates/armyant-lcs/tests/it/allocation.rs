//! The steady-state cycle never allocates (the seeds ran it on a 68HC11).

use crate::common::{msg, rng, system};
use armyant_lcs::{ClassifierSystem, CreditParams, DiscoveryParams, LcsParams, Message};
use rand::Rng as _;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts on the side.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn the_animat_cycle_with_reward_distribution_and_the_ga_does_not_allocate_once_warm() {
    let mut rng = rng(61);
    let ga = DiscoveryParams::Ga {
        period: 50,
        crossover: 0.5,
        mutation: 0.2,
    };
    let credit = CreditParams::RewardDistribution { w_pen: 0.0 };
    let mut lcs = ClassifierSystem::random(LcsParams::default(), credit, ga, &mut rng).unwrap();
    let sensors: Vec<Message> = (0..16u8)
        .map(|i| Message::from_bits(&[false, true, i & 8 != 0, i & 4 != 0, i & 2 != 0, i & 1 != 0]))
        .collect();
    let mut run = |lcs: &mut ClassifierSystem, steps: usize| {
        for _ in 0..steps {
            let s = &sensors[rng.random_range(0..16)];
            let moved = lcs.cycle(std::slice::from_ref(s), &mut rng).len();
            lcs.reinforce(moved as f64 - 0.5, &mut rng);
        }
    };
    run(&mut lcs, 1000);
    assert_eq!(allocations_during(|| run(&mut lcs, 1000)), 0);
}

#[test]
fn a_bucket_brigade_chain_with_internal_postings_does_not_allocate_once_warm() {
    let params = LcsParams {
        all_postings_to_output: false,
        ..crate::common::plain_params(4, 2, 3)
    };
    let lines = [
        "0001 #### : 1000 S=10",
        "1000 0001 : 0100 S=20",
        "0100 #### : 0010 S=5",
    ];
    let credit = CreditParams::BucketBrigade {
        head_tax: 0.01,
        bid_tax: 0.01,
    };
    let mut lcs = system(params, &lines, credit, DiscoveryParams::None);
    let mut rng = rng(62);
    let sensor = [msg("0001")];
    let mut run = |lcs: &mut ClassifierSystem, steps: usize| {
        for t in 0..steps {
            lcs.cycle(&sensor, &mut rng);
            lcs.reinforce(1.0, &mut rng);
            if t % 10 == 9 {
                lcs.end_trial();
            }
        }
    };
    run(&mut lcs, 200);
    assert_eq!(allocations_during(|| run(&mut lcs, 1000)), 0);
}

#[test]
fn the_allocation_counter_sees_an_allocation() {
    let n = allocations_during(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(n >= 1);
}
