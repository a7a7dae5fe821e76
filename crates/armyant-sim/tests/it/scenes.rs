use armyant_sim::scenes::{AnchorsRun, SONAR_BEAMS, anchors_scene};

// Values printed by the numpy baseline, measured with
//   cd shared/baselines && python -c "import numpy_diffdrive as m
//   s = m.Sim(N).sonar(); print(repr(float(s.sum())), int((s < m.RANGE - 1e-6).sum()), s[0].tolist())"
// (numpy float64; the same numbers as its `checksum t=0:` line, with all digits).
// The t = 0 readings are noise-free, so only float summation order separates
// the two sums: 1e-9 relative is far above that and far below any scene change.
const NUMPY_SUM_N100: f64 = 3774.3930546306838;
const NUMPY_HITS_N100: usize = 83;
const NUMPY_SUM_N10000: f64 = 381086.1573588215;
const NUMPY_HITS_N10000: usize = 7302;
const NUMPY_R0: [f64; 8] = [
    5.0,
    4.949747468305833,
    5.0,
    std::f64::consts::SQRT_2, // numpy printed 1.4142135623730951
    1.0,
    1.4142135623730947,
    1.0,
    1.4142135623730947,
];

#[test]
fn the_anchors_checksum_at_t0_equals_the_numpy_baseline_for_100_robots() {
    let c = AnchorsRun::new(100, 0).checksum();
    assert!(
        (c.sum - NUMPY_SUM_N100).abs() < 1e-9 * NUMPY_SUM_N100,
        "{c}"
    );
    assert_eq!(c.hits_below_range, NUMPY_HITS_N100);
    for (a, b) in c.first_robot.iter().zip(NUMPY_R0) {
        assert!((a - b).abs() < 1e-12, "{c}");
    }
    assert_eq!(
        c.to_string(),
        "sum=3774.3931 mean=4.717991 hits<range=83 r0=[5.0, 4.9497, 5.0, 1.4142, 1.0, 1.4142, 1.0, 1.4142]"
    );
}

#[test]
fn the_anchors_checksum_at_t0_equals_the_numpy_baseline_for_10000_robots() {
    let c = AnchorsRun::new(10_000, 0).checksum();
    assert!(
        (c.sum - NUMPY_SUM_N10000).abs() < 1e-9 * NUMPY_SUM_N10000,
        "{c}"
    );
    assert_eq!(c.hits_below_range, NUMPY_HITS_N10000);
}

#[test]
fn the_anchors_scene_has_24_obstacles_counting_the_walls() {
    let (world, swarm, sonar) = anchors_scene(0);
    assert_eq!(world.shapes().len() + 4, 24);
    assert!(world.bounds().is_some());
    assert_eq!(swarm.len(), 100);
    assert_eq!(sonar.beams(), SONAR_BEAMS);
}

#[test]
fn a_nonzero_scene_seed_moves_the_start_poses() {
    let (_, a, _) = anchors_scene(0);
    let (_, b, _) = anchors_scene(1);
    assert_ne!(a.pose(0), b.pose(0));
}

#[test]
fn noisy_readings_stay_within_range_and_differ_from_exact_ones() {
    let mut run = AnchorsRun::new(100, 0);
    run.step();
    assert!(run.readings().iter().all(|&r| (0.0..=5.0).contains(&r)));
    let noisy_sum: f64 = run.readings().iter().sum();
    assert_ne!(noisy_sum, run.checksum().sum);
}
