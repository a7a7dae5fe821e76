//! Measures of a vector quantiser's map: k-means reference, Delaunay edges.

use armyant_core::{Real, Rng};
use rand::Rng as _;

/// `n` points uniform (by area) on the ring `0.5 ≤ r ≤ 1` around `(cx, cy)`.
pub fn ring(n: usize, rng: &mut Rng) -> Vec<Vec<Real>> {
    (0..n)
        .map(|_| {
            let r = (0.25 + 0.75 * rng.random::<Real>()).sqrt();
            let a = std::f64::consts::TAU * rng.random::<Real>();
            vec![r * a.cos(), r * a.sin()]
        })
        .collect()
}

fn sq(a: &[Real], b: &[Real]) -> Real {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Mean squared quantisation error of Lloyd's k-means with k-means++ seeding,
/// best of `restarts`.
pub fn kmeans_msqe(data: &[Vec<Real>], k: usize, restarts: usize, rng: &mut Rng) -> Real {
    let mut best = Real::INFINITY;
    for _ in 0..restarts {
        let mut c: Vec<Vec<Real>> = vec![data[rng.random_range(0..data.len())].clone()];
        let mut d: Vec<Real> = data.iter().map(|x| sq(x, &c[0])).collect();
        while c.len() < k {
            let total: Real = d.iter().sum();
            let mut t = rng.random::<Real>() * total;
            let mut pick = data.len() - 1;
            for (i, di) in d.iter().enumerate() {
                t -= di;
                if t <= 0.0 {
                    pick = i;
                    break;
                }
            }
            c.push(data[pick].clone());
            for (di, x) in d.iter_mut().zip(data) {
                *di = di.min(sq(x, &c[c.len() - 1]));
            }
        }
        let mut err = Real::INFINITY;
        for _ in 0..100 {
            let last = err;
            let mut sum = vec![vec![0.0; data[0].len()]; k];
            let mut cnt = vec![0usize; k];
            err = 0.0;
            for x in data {
                let (j, e) = c
                    .iter()
                    .map(|ci| sq(x, ci))
                    .enumerate()
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap();
                err += e;
                cnt[j] += 1;
                sum[j].iter_mut().zip(x).for_each(|(s, v)| *s += v);
            }
            for j in 0..k {
                if cnt[j] > 0 {
                    c[j] = sum[j].iter().map(|s| s / cnt[j] as Real).collect();
                }
            }
            // Lloyd's error only falls; stop once it has settled.
            if last - err < 1e-7 * err {
                break;
            }
        }
        best = best.min(err / data.len() as Real);
    }
    best
}

/// Whether edge `(a, b)` of the 2-D points `p` is a Delaunay edge: some
/// circle through `a` and `b` holds no other point, i.e. the largest angle
/// `∠a c b` over points `c` left of `ab` plus the largest over points right
/// of it stays below π.
pub fn is_delaunay(p: &[Vec<Real>], a: usize, b: usize) -> bool {
    let (ax, ay, bx, by) = (p[a][0], p[a][1], p[b][0], p[b][1]);
    let (mut left, mut right): (Real, Real) = (0.0, 0.0);
    for (i, c) in p.iter().enumerate() {
        if i == a || i == b {
            continue;
        }
        let cross = (bx - ax) * (c[1] - ay) - (by - ay) * (c[0] - ax);
        let (ux, uy, vx, vy) = (ax - c[0], ay - c[1], bx - c[0], by - c[1]);
        let ang = (ux * vy - uy * vx).abs().atan2(ux * vx + uy * vy);
        if cross > 0.0 {
            left = left.max(ang);
        } else if cross < 0.0 {
            right = right.max(ang);
        } else if ang > 3.0 {
            return false; // a point on the segment itself
        }
    }
    left + right < std::f64::consts::PI - 1e-9
}
