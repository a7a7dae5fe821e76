//! Figure helpers shared by the families: world shapes as the plot crate
//! draws them.

use armyant_plot::MapShape;
use armyant_sim::Shape;

/// A simulator shape as the plot crate draws it.
pub fn map_shape(s: &Shape) -> MapShape {
    match *s {
        Shape::Rect {
            x,
            y,
            half_width,
            half_height,
            angle,
        } => MapShape::Rect {
            x,
            y,
            half_width,
            half_height,
            angle,
        },
        Shape::Circle { x, y, radius } => MapShape::Circle { x, y, radius },
        Shape::Ellipse {
            x,
            y,
            rx,
            ry,
            angle,
        } => MapShape::Ellipse {
            x,
            y,
            rx,
            ry,
            angle,
        },
        Shape::Wall { x1, y1, x2, y2 } => MapShape::Wall { x1, y1, x2, y2 },
    }
}
