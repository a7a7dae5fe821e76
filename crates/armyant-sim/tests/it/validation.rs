use armyant_sim::{Drive, SectorDetector, Shape, SimError, SonarRing, Swarm, World};

fn rule(shape: Shape) -> SimError {
    shape.validate().unwrap_err()
}

#[test]
fn a_circle_radius_must_be_positive() {
    let e = rule(Shape::Circle {
        x: 0.0,
        y: 0.0,
        radius: 0.0,
    });
    assert!(
        matches!(
            e,
            SimError::NotPositive {
                field: "radius",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn rectangle_half_extents_must_be_positive() {
    let e = rule(Shape::Rect {
        x: 0.0,
        y: 0.0,
        half_width: 1.0,
        half_height: -2.0,
        angle: 0.0,
    });
    assert!(
        matches!(
            e,
            SimError::NotPositive {
                field: "half_height",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn ellipse_semi_axes_must_be_positive() {
    let e = rule(Shape::Ellipse {
        x: 0.0,
        y: 0.0,
        rx: 0.0,
        ry: 1.0,
        angle: 0.0,
    });
    assert!(
        matches!(e, SimError::NotPositive { field: "rx", .. }),
        "{e}"
    );
}

#[test]
fn shape_coordinates_must_be_finite() {
    let e = rule(Shape::Circle {
        x: f64::NAN,
        y: 0.0,
        radius: 1.0,
    });
    assert!(matches!(e, SimError::NotFinite { field: "x", .. }), "{e}");
    let e = rule(Shape::Rect {
        x: 0.0,
        y: 0.0,
        half_width: 1.0,
        half_height: 1.0,
        angle: f64::INFINITY,
    });
    assert!(
        matches!(e, SimError::NotFinite { field: "angle", .. }),
        "{e}"
    );
}

#[test]
fn a_wall_must_have_length() {
    let e = rule(Shape::Wall {
        x1: 1.0,
        y1: 1.0,
        x2: 1.0,
        y2: 1.0,
    });
    assert!(matches!(e, SimError::ZeroLengthWall { .. }), "{e}");
}

#[test]
fn a_world_names_the_index_of_its_invalid_obstacle() {
    let shapes = vec![
        Shape::Circle {
            x: 0.0,
            y: 0.0,
            radius: 1.0,
        },
        Shape::Circle {
            x: 0.0,
            y: 0.0,
            radius: -1.0,
        },
    ];
    let e = World::new(shapes).unwrap_err();
    let SimError::Obstacle { index, source } = e else {
        panic!("wrong variant {e}")
    };
    assert_eq!(index, 1);
    assert!(matches!(*source, SimError::NotPositive { .. }));
}

#[test]
fn arena_bounds_must_enclose_an_area() {
    let e = World::new(vec![])
        .unwrap()
        .try_with_bounds(0.0, 0.0, 0.0, 5.0)
        .unwrap_err();
    assert!(matches!(e, SimError::EmptyBounds { .. }), "{e}");
}

#[test]
fn a_sonar_min_range_must_not_exceed_its_max_range() {
    let s = SonarRing {
        min_range: 6.0,
        ..SonarRing::evenly_spaced(8, 5.0, 0.0)
    };
    assert!(matches!(s.validate(), Err(SimError::RangeOrder { .. })));
}

#[test]
fn sonar_noise_must_not_be_negative() {
    let s = SonarRing::evenly_spaced(8, 5.0, -0.1);
    assert!(matches!(
        s.validate(),
        Err(SimError::Negative { field: "noise", .. })
    ));
}

#[test]
fn a_sonar_beam_needs_at_least_one_ray() {
    let s = SonarRing {
        rays_per_beam: 0,
        ..SonarRing::evenly_spaced(8, 5.0, 0.0)
    };
    assert!(matches!(
        s.validate(),
        Err(SimError::NoRays {
            field: "rays_per_beam"
        })
    ));
}

#[test]
fn a_sector_detector_needs_a_positive_range_and_rays() {
    let d = SectorDetector {
        center: 0.0,
        half_width: 0.5,
        range: 0.0,
        rays: 3,
    };
    assert!(matches!(
        d.validate(),
        Err(SimError::NotPositive { field: "range", .. })
    ));
    let d = SectorDetector {
        range: 1.0,
        rays: 0,
        ..d
    };
    assert!(matches!(
        d.validate(),
        Err(SimError::NoRays { field: "rays" })
    ));
}

#[test]
fn a_differential_drive_half_track_must_be_positive() {
    let e = Drive::Differential { half_track: 0.0 }
        .validate()
        .unwrap_err();
    assert!(matches!(
        e,
        SimError::NotPositive {
            field: "half_track",
            ..
        }
    ));
}

#[test]
fn a_swarm_rejects_a_non_finite_start_pose() {
    let poses = [armyant_sim::Pose::new(0.0, f64::NAN, 0.0)];
    let e = Swarm::new(&poses, 0.2, 0.15).unwrap_err();
    assert!(matches!(e, SimError::Robot { index: 0, .. }), "{e}");
}

#[test]
fn valid_descriptions_pass_validation() {
    assert!(
        Shape::Wall {
            x1: 0.0,
            y1: 0.0,
            x2: 1.0,
            y2: 0.0
        }
        .validate()
        .is_ok()
    );
    assert!(SonarRing::evenly_spaced(8, 5.0, 0.01).validate().is_ok());
    assert!(Drive::Synchro.validate().is_ok());
}
