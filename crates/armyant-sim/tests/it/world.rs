use crate::EPS;
use armyant_sim::{Shape, World};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

fn one(shape: Shape) -> World {
    World::new(vec![shape]).unwrap()
}

#[test]
fn a_ray_hits_an_axis_aligned_rectangle_at_its_near_face() {
    let w = one(Shape::rect_from_corners(4.0, -1.0, 6.0, 1.0));
    assert!((w.cast_ray(0.0, 0.0, 0.0, 10.0).unwrap() - 4.0).abs() < EPS);
    assert_eq!(w.cast_ray(0.0, 0.0, PI, 10.0), None);
}

#[test]
fn a_ray_hits_a_rotated_rectangle_at_its_corner() {
    // A 2 × 2 square rotated 45° about (5, 0): its left corner is at x = 5 − √2.
    let w = one(Shape::Rect {
        x: 5.0,
        y: 0.0,
        half_width: 1.0,
        half_height: 1.0,
        angle: FRAC_PI_4,
    });
    let t = w.cast_ray(0.0, 0.0, 0.0, 10.0).unwrap();
    assert!((t - (5.0 - 2f64.sqrt())).abs() < EPS, "{t}");
}

#[test]
fn a_ray_hits_a_circle_at_centre_distance_minus_radius() {
    let w = one(Shape::Circle {
        x: 0.0,
        y: 7.0,
        radius: 2.0,
    });
    assert!((w.cast_ray(0.0, 0.0, FRAC_PI_2, 10.0).unwrap() - 5.0).abs() < EPS);
}

#[test]
fn a_ray_hits_an_ellipse_within_the_polygon_approximation() {
    let w = one(Shape::Ellipse {
        x: 10.0,
        y: 0.0,
        rx: 3.0,
        ry: 1.0,
        angle: 0.0,
    });
    // Along the major axis a vertex lies exactly on the ellipse.
    assert!((w.cast_ray(0.0, 0.0, 0.0, 20.0).unwrap() - 7.0).abs() < EPS);
    // Across the minor axis the inscribed polygon is at most 0.5 % inside.
    let t = w.cast_ray(10.0, -5.0, FRAC_PI_2, 20.0).unwrap();
    assert!((t - 4.0).abs() < 0.005, "{t}");
}

#[test]
fn a_ray_hits_a_wall_segment_but_passes_its_end() {
    let w = one(Shape::Wall {
        x1: 3.0,
        y1: -1.0,
        x2: 3.0,
        y2: 1.0,
    });
    assert!((w.cast_ray(0.0, 0.0, 0.0, 10.0).unwrap() - 3.0).abs() < EPS);
    assert_eq!(w.cast_ray(0.0, 2.0, 0.0, 10.0), None);
}

#[test]
fn a_ray_hits_the_arena_bound_it_faces() {
    let w = World::new(vec![])
        .unwrap()
        .with_bounds(0.0, 0.0, 10.0, 10.0);
    assert!((w.cast_ray(2.0, 3.0, PI, 10.0).unwrap() - 2.0).abs() < EPS);
    assert!((w.cast_ray(2.0, 3.0, FRAC_PI_4, 20.0).unwrap() - 7.0 * 2f64.sqrt()).abs() < EPS);
    assert_eq!(
        w.cast_ray(-1.0, 3.0, 0.0, 5.0),
        Some(0.0),
        "outside the arena is solid"
    );
}

#[test]
fn hits_beyond_max_range_are_not_reported() {
    let w = one(Shape::Circle {
        x: 6.0,
        y: 0.0,
        radius: 0.5,
    });
    assert_eq!(w.cast_ray(0.0, 0.0, 0.0, 5.0), None);
    assert!(w.cast_ray(0.0, 0.0, 0.0, 5.5).is_some());
}

#[test]
fn a_ray_from_inside_an_obstacle_hits_at_zero() {
    let w = one(Shape::Circle {
        x: 0.0,
        y: 0.0,
        radius: 1.0,
    });
    assert_eq!(w.cast_ray(0.2, 0.0, 0.0, 5.0), Some(0.0));
}

#[test]
fn the_nearest_of_several_obstacles_in_different_cells_is_reported() {
    let mut shapes: Vec<Shape> = (0..50)
        .map(|i| Shape::Circle {
            x: 2.0 + i as f64 * 4.0,
            y: 0.0,
            radius: 0.5,
        })
        .collect();
    shapes.push(Shape::Wall {
        x1: 150.0,
        y1: -50.0,
        x2: 150.0,
        y2: 50.0,
    });
    let w = World::new(shapes).unwrap().with_cell_size(3.0).unwrap();
    assert!((w.cast_ray(-10.0, 0.0, 0.0, 1000.0).unwrap() - 11.5).abs() < EPS);
    assert!((w.cast_ray(0.0, 10.0, 0.0, 1000.0).unwrap() - 150.0).abs() < EPS);
    // From the far side the last circle (x = 198) comes before the wall.
    assert!((w.cast_ray(300.0, 0.0, PI, 1000.0).unwrap() - 101.5).abs() < EPS);
}

#[test]
fn a_disc_collides_only_when_it_overlaps() {
    let w = one(Shape::rect_from_corners(0.0, 0.0, 2.0, 2.0));
    assert!(w.disc_collides(2.1, 1.0, 0.2));
    assert!(!w.disc_collides(2.3, 1.0, 0.2));
    assert!(w.disc_collides(1.0, 1.0, 0.1), "inside counts");
    // Near a corner: the disc's box overlaps the rectangle but the disc does not.
    assert!(!w.disc_collides(2.15, 2.15, 0.2));
}

#[test]
fn a_disc_collides_with_a_circle_when_centres_are_closer_than_the_radii_sum() {
    let w = one(Shape::Circle {
        x: 0.0,
        y: 0.0,
        radius: 1.0,
    });
    assert!(w.disc_collides(1.19, 0.0, 0.2));
    assert!(!w.disc_collides(1.21, 0.0, 0.2));
}

#[test]
fn a_disc_collides_with_a_wall_segment_it_crosses() {
    let w = one(Shape::Wall {
        x1: 0.0,
        y1: 0.0,
        x2: 10.0,
        y2: 0.0,
    });
    assert!(w.disc_collides(5.0, 0.1, 0.2));
    assert!(!w.disc_collides(5.0, 0.3, 0.2));
}

#[test]
fn a_disc_collides_when_it_pokes_through_the_arena_wall() {
    let w = World::new(vec![])
        .unwrap()
        .with_bounds(0.0, 0.0, 10.0, 10.0);
    assert!(w.disc_collides(0.1, 5.0, 0.2));
    assert!(w.disc_collides(5.0, 9.9, 0.2));
    assert!(!w.disc_collides(5.0, 5.0, 0.2));
    assert!(w.disc_collides(f64::NAN, 5.0, 0.2), "NaN positions collide");
}

#[test]
fn nearest_distance_measures_to_the_closest_surface() {
    let w = World::new(vec![
        Shape::Circle {
            x: 0.0,
            y: 0.0,
            radius: 1.0,
        },
        Shape::rect_from_corners(10.0, -1.0, 12.0, 1.0),
    ])
    .unwrap()
    .with_bounds(-20.0, -20.0, 20.0, 20.0);
    assert!((w.nearest_distance(3.0, 0.0) - 2.0).abs() < EPS);
    assert!((w.nearest_distance(8.0, 0.0) - 2.0).abs() < EPS);
    assert!(
        (w.nearest_distance(15.0, 15.0) - 5.0).abs() < EPS,
        "the wall is nearest"
    );
    assert_eq!(w.nearest_distance(0.5, 0.0), 0.0);
    assert_eq!(
        World::new(vec![]).unwrap().nearest_distance(1.0, 1.0),
        f64::INFINITY
    );
}

#[test]
fn nearest_distance_agrees_with_brute_force_over_a_grid_of_points() {
    let (world, _, _) = armyant_sim::scenes::anchors_scene(0);
    let circles = World::new(world.shapes().to_vec()).unwrap();
    for ix in 0..40 {
        for iy in 0..40 {
            let (x, y) = (ix as f64 * 2.5 + 0.3, iy as f64 * 2.5 + 0.7);
            let brute = world
                .shapes()
                .iter()
                .map(|s| one(s.clone()).nearest_distance(x, y))
                .fold(f64::INFINITY, f64::min);
            assert!(
                (circles.nearest_distance(x, y) - brute).abs() < EPS,
                "at ({x}, {y})"
            );
        }
    }
}

#[test]
fn the_world_keeps_the_shapes_it_was_given() {
    let shapes = vec![Shape::Circle {
        x: 1.0,
        y: 2.0,
        radius: 3.0,
    }];
    assert_eq!(World::new(shapes.clone()).unwrap().shapes(), &shapes[..]);
}

// ---------------------------------------------------------------- sliding contact (issue 14)

#[test]
fn a_disc_driven_obliquely_into_a_wall_slides_along_it() {
    // A wall along y = 10 (rect from y = 10 to 12); the disc (r = 1) moves
    // up and right by (10, 10) from (0, 0).
    let w = World::new(vec![Shape::rect_from_corners(-100.0, 10.0, 100.0, 12.0)]).unwrap();
    let (x, y) = w.slide_disc(0.0, 0.0, 10.0, 10.0, 1.0);
    // First contact at y = 9 (after 9 of 10 units along each axis); the
    // rest (1, 1) loses its normal (y) part: the disc ends at (10, 9).
    assert!((y - 9.0).abs() < 1e-6, "y = {y}");
    assert!((x - 10.0).abs() < 1e-6, "x = {x}");
    assert!(!w.disc_collides(x, y, 1.0));
}

#[test]
fn a_disc_driven_head_on_into_a_wall_stops_at_the_contact() {
    let w = World::new(vec![Shape::rect_from_corners(-100.0, 10.0, 100.0, 12.0)]).unwrap();
    let (x, y) = w.slide_disc(0.0, 0.0, 0.0, 9.5, 1.0);
    assert!(x.abs() < 1e-9 && (y - 9.0).abs() < 1e-6, "({x}, {y})");
}

#[test]
fn a_free_move_is_unchanged_by_sliding() {
    let w = World::new(vec![Shape::Circle {
        x: 50.0,
        y: 50.0,
        radius: 5.0,
    }])
    .unwrap();
    assert_eq!(w.slide_disc(0.0, 0.0, 3.0, 4.0, 1.0), (3.0, 4.0));
    assert_eq!(w.free_fraction(0.0, 0.0, 3.0, 4.0, 1.0), 1.0);
}

#[test]
fn the_contact_normal_of_a_disc_on_a_circle_points_from_its_centre() {
    let w = World::new(vec![Shape::Circle {
        x: 0.0,
        y: 0.0,
        radius: 5.0,
    }])
    .unwrap();
    let (nx, ny) = w.contact_normal(0.0, 6.0, 1.0, 1e-6).unwrap();
    assert!(nx.abs() < 1e-9 && (ny - 1.0).abs() < 1e-9, "({nx}, {ny})");
    assert_eq!(w.contact_normal(0.0, 20.0, 1.0, 1e-6), None);
}

#[test]
fn sliding_along_an_arena_wall_keeps_the_disc_inside() {
    let w = World::new(vec![])
        .unwrap()
        .with_bounds(0.0, 0.0, 100.0, 100.0);
    let (x, y) = w.slide_disc(50.0, 95.0, 10.0, 10.0, 1.0);
    assert!(
        (y - 99.0).abs() < 1e-6 && (x - 60.0).abs() < 1e-6,
        "({x}, {y})"
    );
    assert!(w.disc_inside_bounds(x, y, 1.0));
}
