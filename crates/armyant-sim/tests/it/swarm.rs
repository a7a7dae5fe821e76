use armyant_core::SeedStreams;
use armyant_sim::scenes::{AnchorsRun, anchors_scene_n};
use armyant_sim::{Pose, Shape, SonarRing, Swarm, World, differential_step};
use proptest::prelude::*;
use rand::Rng as _;

#[test]
fn a_blocked_robot_keeps_its_position_but_turns() {
    let world = World::new(vec![Shape::rect_from_corners(1.0, -1.0, 2.0, 1.0)]).unwrap();
    let mut swarm = Swarm::new(
        &[Pose::new(0.75, 0.0, 0.0), Pose::new(-5.0, 0.0, 0.0)],
        0.2,
        0.15,
    )
    .unwrap();
    let rejected = swarm.step_differential(&world, &[0.9, 0.9], &[1.0, 1.0], 0.5);
    assert_eq!(rejected, 1);
    let blocked = swarm.pose(0).unwrap();
    assert_eq!((blocked.x, blocked.y), (0.75, 0.0));
    let expected = differential_step(Pose::new(0.75, 0.0, 0.0), 0.9, 1.0, 0.15, 0.5);
    assert_eq!(blocked.theta, expected.theta);
    assert_eq!(
        swarm.pose(1).unwrap(),
        differential_step(Pose::new(-5.0, 0.0, 0.0), 0.9, 1.0, 0.15, 0.5)
    );
}

#[test]
fn robots_that_start_free_never_overlap_an_obstacle_in_the_anchors_scene() {
    let (world, all, _) = anchors_scene_n(400, 0);
    let free: Vec<Pose> = all
        .poses()
        .filter(|p| !world.disc_collides(p.x, p.y, 0.2))
        .collect();
    assert!(
        free.len() > 350,
        "most start poses are free ({})",
        free.len()
    );
    let mut swarm = Swarm::new(&free, 0.2, 0.15).unwrap();
    let mut rng = SeedStreams::new(11).stream("test");
    let n = swarm.len();
    let (mut vl, mut vr) = (vec![0.0; n], vec![0.0; n]);
    let mut rejected = 0;
    for _ in 0..300 {
        for i in 0..n {
            // Fast wheels (up to 3 m/s) so that robots reach obstacles often.
            vl[i] = rng.random_range(-1.0..3.0);
            vr[i] = rng.random_range(-1.0..3.0);
        }
        rejected += swarm.step_differential(&world, &vl, &vr, 0.1);
        for p in swarm.poses() {
            assert!(
                !world.disc_collides(p.x, p.y, 0.2),
                "robot overlaps at {p:?}"
            );
        }
    }
    assert!(
        rejected > 100,
        "the test must exercise rejection ({rejected})"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn a_step_never_moves_a_free_robot_into_an_obstacle(
        x in 0.5f64..99.5, y in 0.5f64..99.5, theta in -3.2f64..3.2,
        vl in -5.0f64..5.0, vr in -5.0f64..5.0, dt in 0.01f64..1.0,
    ) {
        let (world, _, _) = anchors_scene_n(0, 0);
        prop_assume!(!world.disc_collides(x, y, 0.2));
        let mut swarm = Swarm::new(&[Pose::new(x, y, theta)], 0.2, 0.15).unwrap();
        swarm.step_differential(&world, &[vl], &[vr], dt);
        let p = swarm.pose(0).unwrap();
        prop_assert!(!world.disc_collides(p.x, p.y, 0.2));
    }

    #[test]
    fn swarm_sensing_equals_one_sonar_read_per_robot(
        x in 0.5f64..99.5, y in 0.5f64..99.5, theta in -3.2f64..3.2,
    ) {
        let (world, _, _) = anchors_scene_n(0, 0);
        let sonar = SonarRing::evenly_spaced(8, 5.0, 0.0);
        let swarm = Swarm::new(&[Pose::new(x, y, theta)], 0.2, 0.15).unwrap();
        let mut rng = SeedStreams::new(0).stream("test");
        let (mut a, mut b) = ([0.0; 8], [0.0; 8]);
        swarm.sense(&world, &sonar, &mut rng, &mut a);
        sonar.read(&world, Pose::new(x, y, theta), &mut rng, &mut b);
        for (p, q) in a.iter().zip(&b) {
            prop_assert!((p - q).abs() < 1e-12);
        }
        // And each reading equals a direct ray cast.
        for (k, r) in a.iter().enumerate() {
            let angle = theta + std::f64::consts::TAU * k as f64 / 8.0;
            let direct = world.cast_ray(x, y, angle, 5.0).unwrap_or(5.0);
            prop_assert!((r - direct).abs() < 1e-9, "beam {} {} vs {}", k, r, direct);
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_swarm_state_and_readings() {
    let run = |seed| {
        let mut r = AnchorsRun::new(200, seed);
        for _ in 0..50 {
            r.step();
        }
        (r.swarm.clone(), r.readings().to_vec())
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5).1, run(6).1);
}

#[test]
fn the_sonar_shortcut_reads_walls_and_obstacles_at_the_edge_of_range() {
    // Robots placed just inside, at, and just beyond the sonar's reach of a
    // wall and of an obstacle, plus one in open floor: each noise-free
    // swarm reading must equal a fresh ray cast along the same beam.
    let world = World::new(vec![Shape::Circle {
        x: 50.0,
        y: 50.0,
        radius: 1.0,
    }])
    .unwrap()
    .with_bounds(0.0, 0.0, 100.0, 100.0);
    let sonar = SonarRing::evenly_spaced(8, 5.0, 0.0);
    let mut poses = Vec::new();
    for gap in [4.99, 5.0, 5.000_001, 5.01, 7.0] {
        // Beam 0 (dead ahead) faces the left wall, the top wall, the circle.
        poses.push(Pose::new(gap, 30.0, std::f64::consts::PI));
        poses.push(Pose::new(30.0, 100.0 - gap, std::f64::consts::FRAC_PI_2));
        poses.push(Pose::new(50.0 - 1.0 - gap, 50.0, 0.0));
    }
    poses.push(Pose::new(25.0, 75.0, 0.0));
    let swarm = Swarm::new(&poses, 0.2, 0.15).unwrap();
    let mut out = vec![0.0; poses.len() * 8];
    let mut rng = SeedStreams::new(0).stream("unused");
    swarm.sense(&world, &sonar, &mut rng, &mut out);
    let mut hits = 0;
    for (p, got) in poses.iter().zip(out.chunks_exact(8)) {
        for (a, g) in sonar.angles.iter().zip(got) {
            let want = world.cast_ray(p.x, p.y, p.theta + a, 5.0).unwrap_or(5.0);
            assert!(
                (g - want).abs() < 1e-9,
                "pose {p:?} beam {a}: {g} vs {want}"
            );
            hits += usize::from(want < 5.0);
        }
    }
    assert!(
        hits >= 3,
        "the placements must put walls and the obstacle in range"
    );
    assert_eq!(
        &out[out.len() - 8..],
        &[5.0; 8],
        "open floor reads max range"
    );
}
