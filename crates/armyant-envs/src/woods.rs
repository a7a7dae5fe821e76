//! Woods1 and Woods2 (SPEC §2.4): toroidal grid worlds with food,
//! 8-neighbour sensing and 8 moves (Wilson 1994, 1995).
//!
//! Cells: `*` empty, `O` and `Q` obstacles (two kinds of "tree"), `F` and
//! `G` food. The animat senses its eight neighbours clockwise from north
//! (N, NE, E, SE, S, SW, W, NW), each coded with Wilson's three bits —
//! empty `000`, `O` `010`, `Q` `011`, `F` `110`, `G` `111` — so the input has
//! 24 bits, neighbour `k` at bits `3k..3k+3`, most significant first; bit `j`
//! is packed at bit `j % 64` of word `j / 64`. Action `a` moves to neighbour
//! `a` (0 = N … 7 = NW, `y` growing downward); a move into an obstacle
//! leaves the animat in place with reward 0; a move onto food pays 1 and
//! ends the problem. Each problem starts on a uniformly random empty cell.
//! The maps are the reference files, embedded.
//!
//! ```
//! use armyant_envs::woods::Woods;
//! let w = Woods::builtin("woods2").unwrap();
//! assert_eq!((w.width(), w.height()), (30, 15));
//! assert!((w.optimal_mean_steps() - 1.6875).abs() < 1e-12);
//! ```

use armyant_core::{Environment, Outcome, Rng};
use rand::Rng as _;
use thiserror::Error;

/// Woods1 (Wilson 1994): a 5 × 5 tile, one food cell.
pub const WOODS1: &str = include_str!("../maps/woods1.txt");
/// Woods2 (Wilson 1995): 30 × 15, two kinds of tree and of food.
pub const WOODS2: &str = include_str!("../maps/woods2.txt");

/// Moves `(dx, dy)` of actions 0..8: N, NE, E, SE, S, SW, W, NW.
pub const MOVES: [(i64, i64); 8] = [
    (0, -1),
    (1, -1),
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
];

/// Input length: 8 neighbours × 3 bits.
pub const INPUT_BITS: usize = 24;

/// A map that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum WoodsError {
    /// No map of that name is built in.
    #[error("no built-in Woods map {0:?} (expected woods1, woods2)")]
    UnknownMap(String),
    /// A character other than `* O Q F G`.
    #[error("map line {line}, column {column}: {found:?} is not one of * O Q F G")]
    BadCell {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The character found.
        found: char,
    },
    /// Lines of different lengths, or no lines.
    #[error("map is not a non-empty rectangle (line {line} has {got} cells, expected {expected})")]
    NotRectangular {
        /// 1-based line.
        line: usize,
        /// Its cells.
        got: usize,
        /// The first line's cells.
        expected: usize,
    },
    /// No empty cell to start from, or no food.
    #[error("map needs at least one empty cell and one food cell")]
    Degenerate,
}

/// One Woods world with the animat's position.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Woods {
    cells: Vec<u8>,
    w: usize,
    h: usize,
    empty: Vec<(usize, usize)>,
    pos: (usize, usize),
}

fn code(c: u8) -> u32 {
    match c {
        b'O' => 0b010,
        b'Q' => 0b011,
        b'F' => 0b110,
        b'G' => 0b111,
        _ => 0b000,
    }
}

fn is_food(c: u8) -> bool {
    c == b'F' || c == b'G'
}

fn is_obstacle(c: u8) -> bool {
    c == b'O' || c == b'Q'
}

impl Woods {
    /// Parses a map (blank lines ignored).
    pub fn parse(text: &str) -> Result<Woods, WoodsError> {
        let mut cells = Vec::new();
        let (mut w, mut h) = (0, 0);
        for (l, line) in text.lines().enumerate() {
            let line = line.trim_end();
            if line.is_empty() {
                continue;
            }
            for (c, ch) in line.chars().enumerate() {
                if !matches!(ch, '*' | 'O' | 'Q' | 'F' | 'G') {
                    return Err(WoodsError::BadCell {
                        line: l + 1,
                        column: c + 1,
                        found: ch,
                    });
                }
                cells.push(ch as u8);
            }
            let n = line.chars().count();
            if h == 0 {
                w = n;
            } else if n != w {
                return Err(WoodsError::NotRectangular {
                    line: l + 1,
                    got: n,
                    expected: w,
                });
            }
            h += 1;
        }
        if h == 0 {
            return Err(WoodsError::NotRectangular {
                line: 1,
                got: 0,
                expected: 1,
            });
        }
        let mut empty = Vec::new();
        for y in 0..h {
            for x in 0..w {
                if cells[y * w + x] == b'*' {
                    empty.push((x, y));
                }
            }
        }
        if empty.is_empty() || !cells.iter().any(|&c| is_food(c)) {
            return Err(WoodsError::Degenerate);
        }
        let pos = empty[0];
        Ok(Woods {
            cells,
            w,
            h,
            empty,
            pos,
        })
    }

    /// `woods1` or `woods2`.
    pub fn builtin(name: &str) -> Result<Woods, WoodsError> {
        match name {
            "woods1" => Woods::parse(WOODS1),
            "woods2" => Woods::parse(WOODS2),
            other => Err(WoodsError::UnknownMap(other.to_string())),
        }
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.w
    }

    /// Height in cells.
    pub fn height(&self) -> usize {
        self.h
    }

    /// The animat's cell `(x, y)`.
    pub fn position(&self) -> (usize, usize) {
        self.pos
    }

    /// Puts the animat on `(x, y)` (wrapped onto the torus).
    pub fn place(&mut self, x: usize, y: usize) {
        self.pos = (x % self.w, y % self.h);
    }

    fn neighbour(&self, (x, y): (usize, usize), a: usize) -> (usize, usize) {
        let (dx, dy) = MOVES[a];
        (
            (x as i64 + dx).rem_euclid(self.w as i64) as usize,
            (y as i64 + dy).rem_euclid(self.h as i64) as usize,
        )
    }

    fn cell(&self, (x, y): (usize, usize)) -> u8 {
        self.cells[y * self.w + x]
    }

    /// Puts the animat on a uniformly random empty cell.
    pub fn reset_position(&mut self, rng: &mut Rng) {
        self.pos = self.empty[rng.random_range(0..self.empty.len())];
    }

    /// The 24-bit sensation at the animat's cell.
    pub fn sensation(&self) -> u32 {
        (0..8).fold(0u32, |acc, a| {
            let c = code(self.cell(self.neighbour(self.pos, a)));
            acc | (((c >> 2) & 1) << (3 * a))
                | (((c >> 1) & 1) << (3 * a + 1))
                | ((c & 1) << (3 * a + 2))
        })
    }

    /// The sensation packed into one `u64` word (bit `j` = input bit `j`).
    pub fn observe(&self, out: &mut [u64]) {
        out[0] = u64::from(self.sensation());
    }

    /// Moves by action `a` (0..8): the reward and whether food was reached.
    pub fn move_by(&mut self, a: usize) -> (f64, bool) {
        let next = self.neighbour(self.pos, a % 8);
        let c = self.cell(next);
        if is_obstacle(c) {
            return (0.0, false);
        }
        self.pos = next;
        if is_food(c) {
            (1.0, true)
        } else {
            (0.0, false)
        }
    }

    /// The shortest number of steps to food from `(x, y)` (breadth-first
    /// over empty cells), `None` when no food is reachable.
    pub fn steps_to_food(&self, start: (usize, usize)) -> Option<usize> {
        let mut dist = vec![usize::MAX; self.w * self.h];
        let mut queue = std::collections::VecDeque::new();
        dist[start.1 * self.w + start.0] = 0;
        queue.push_back(start);
        while let Some(p) = queue.pop_front() {
            let d = dist[p.1 * self.w + p.0];
            for a in 0..8 {
                let q = self.neighbour(p, a);
                let c = self.cell(q);
                if is_food(c) {
                    return Some(d + 1);
                }
                let k = q.1 * self.w + q.0;
                if c == b'*' && dist[k] == usize::MAX {
                    dist[k] = d + 1;
                    queue.push_back(q);
                }
            }
        }
        None
    }

    /// The optimal mean steps to food over all start cells (1.6875 for
    /// Woods1; Woods2's is the same by construction of its tiles).
    pub fn optimal_mean_steps(&self) -> f64 {
        let total: usize = self
            .empty
            .iter()
            .map(|&p| self.steps_to_food(p).unwrap_or(0))
            .sum();
        total as f64 / self.empty.len() as f64
    }
}

/// One problem per episode: `reset` starts on a random empty cell;
/// `step` moves (observation = the packed 24-bit sensation).
impl Environment for Woods {
    type Observation = u64;
    type Action = usize;

    fn reset(&mut self, rng: &mut Rng) -> u64 {
        self.reset_position(rng);
        u64::from(self.sensation())
    }

    fn step(&mut self, action: &usize, _rng: &mut Rng) -> Outcome<u64> {
        let (payoff, done) = self.move_by(*action);
        Outcome {
            observation: u64::from(self.sensation()),
            payoff,
            // Woods has no step cap of its own: an episode ends only at food.
            terminated: done,
            truncated: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_parse_and_have_the_known_optimum() {
        let w1 = Woods::builtin("woods1").unwrap();
        assert_eq!((w1.width(), w1.height()), (5, 5));
        assert!((w1.optimal_mean_steps() - 1.6875).abs() < 1e-12);
        let w2 = Woods::builtin("woods2").unwrap();
        assert!((w2.optimal_mean_steps() - 1.6875).abs() < 1e-12);
        assert!(matches!(
            Woods::builtin("woods9"),
            Err(WoodsError::UnknownMap(_))
        ));
        assert!(matches!(
            Woods::parse("**\n*X\n"),
            Err(WoodsError::BadCell {
                line: 2,
                column: 2,
                found: 'X'
            })
        ));
    }

    #[test]
    fn sensing_moving_and_food() {
        // Woods1: food at (2, 2); obstacles at columns 0–1 rows 2–4, 0–2 rows 3–4.
        let mut w = Woods::builtin("woods1").unwrap();
        w.place(2, 1); // the food is south
        let s = w.sensation();
        assert_eq!((s >> 12) & 0b111, 0b011, "S = F coded 110, MSB first");
        // NW at (1,0) empty; SW at (1,2) = O coded 010 → bits (0,1,0).
        assert_eq!((s >> 15) & 0b111, 0b010);
        assert_eq!(w.move_by(5), (0.0, false), "SW is a tree: stay");
        assert_eq!(w.position(), (2, 1));
        assert_eq!(w.move_by(4), (1.0, true));
        // Toroidal: from (0, 0) north wraps to (0, 4), an obstacle.
        w.place(0, 0);
        assert_eq!(w.move_by(0), (0.0, false));
        assert_eq!(w.move_by(6), (0.0, false), "west wraps to (4, 0), empty");
        assert_eq!(w.position(), (4, 0));
    }
}
