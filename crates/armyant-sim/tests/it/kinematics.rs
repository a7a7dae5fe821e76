use crate::EPS;
use armyant_sim::{Drive, Pose, differential_step, synchro_step};
use std::f64::consts::{FRAC_PI_2, PI};

#[test]
fn equal_wheel_speeds_drive_straight_along_the_heading() {
    let p = differential_step(Pose::new(1.0, 2.0, FRAC_PI_2), 0.5, 0.5, 0.15, 4.0);
    assert!((p.x - 1.0).abs() < EPS);
    assert!((p.y - 4.0).abs() < EPS);
    assert!((p.theta - FRAC_PI_2).abs() < EPS);
}

#[test]
fn opposite_wheel_speeds_pivot_on_the_spot() {
    // ω = (vR − vL)/(2·half_track) = (0.3 + 0.3)/0.6 = 1 rad/s; v = 0.
    let p = differential_step(Pose::new(3.0, -1.0, 0.0), -0.3, 0.3, 0.3, 0.5);
    assert!((p.x - 3.0).abs() < EPS && (p.y + 1.0).abs() < EPS);
    assert!((p.theta - 0.5).abs() < EPS);
}

#[test]
fn a_quarter_circle_arc_ends_where_geometry_says() {
    // v = 1, ω = 1 for π/2 s: a quarter of the unit circle from (0,0) heading +x
    // ends at (1, 1) heading +y.
    let p = differential_step(Pose::default(), 0.85, 1.15, 0.15, FRAC_PI_2);
    assert!((p.x - 1.0).abs() < 1e-12, "{p:?}");
    assert!((p.y - 1.0).abs() < 1e-12, "{p:?}");
    assert!((p.theta - FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn synchro_drive_translates_and_rotates_by_its_commands() {
    let p = synchro_step(Pose::new(0.0, 0.0, PI), 2.0, 0.0, 1.5);
    assert!((p.x + 3.0).abs() < EPS && p.y.abs() < EPS);
    let q = synchro_step(Pose::default(), 0.0, -1.0, 1.0);
    assert!((q.theta + 1.0).abs() < EPS && q.x == 0.0 && q.y == 0.0);
}

#[test]
fn headings_are_wrapped_into_minus_pi_to_pi() {
    let p = synchro_step(Pose::new(0.0, 0.0, 3.0), 0.0, 1.0, 1.0);
    assert!((p.theta - (4.0 - 2.0 * PI)).abs() < EPS);
}

#[test]
fn the_drive_enum_dispatches_to_the_matching_step() {
    let start = Pose::new(1.0, 1.0, 0.2);
    let d = Drive::Differential { half_track: 0.2 };
    assert_eq!(
        d.step(start, 0.1, 0.4, 0.3),
        differential_step(start, 0.1, 0.4, 0.2, 0.3)
    );
    assert_eq!(
        Drive::Synchro.step(start, 0.7, -0.2, 0.3),
        synchro_step(start, 0.7, -0.2, 0.3)
    );
}
