//! The DCS as an unsupervised vector quantiser: a ring and two blobs.

use crate::quality::{is_delaunay, kmeans_msqe, ring};
use armyant_core::{Real, SeedStreams};
use armyant_dcs::{Dcs, DcsParams, Forgetting};
use rand::Rng as _;

fn train(data: &[Vec<Real>], max_units: usize, passes: usize, forgetting: Forgetting) -> Dcs {
    let mut p = DcsParams::new(2, 0);
    p.max_units = max_units;
    p.forgetting = forgetting;
    // The MATLAB DCS-GCS demo's steps (dcs-notes.md §1.4 item 8): smaller
    // than the notes' numpy ones, so the frozen-rate jitter of the centres
    // adds less to the quantisation error.
    p.eps_bmu = 0.05;
    p.eps_neighbour = 0.005;
    let mut d = Dcs::new(p).unwrap();
    d.insert(&data[0], &[], None).unwrap();
    d.insert(&data[1], &[], Some(0)).unwrap();
    for pass in 0..=passes {
        if pass == passes {
            // One last pass at a fifth of the steps: the frozen-rate jitter
            // of the centres is what separates the map from k-means.
            d.set_rates(0.01, 0.001).unwrap();
        }
        for x in data {
            d.learn_unsupervised(x).unwrap();
        }
    }
    d
}

/// Quantisation error ratio to k-means, Delaunay fraction, share of edge
/// midpoints inside the ring, components and unit count after training on
/// 10,000 ring points.
fn ring_measures(forgetting: Forgetting) -> (Real, Real, Real, usize, usize) {
    let streams = SeedStreams::new(2026);
    let data = ring(10_000, &mut streams.stream("ring/data"));
    let d = train(&data, 40, 1, forgetting);
    let k = d.len();
    let centres: Vec<Vec<Real>> = (0..k).map(|i| d.centre(i).to_vec()).collect();
    let ratio =
        d.quantisation_error(&data) / kmeans_msqe(&data, k, 2, &mut streams.stream("ring/kmeans"));
    let edges = d.edges();
    let share = |f: &dyn Fn(usize, usize) -> bool| {
        edges.iter().filter(|&&(a, b)| f(a, b)).count() as Real / edges.len() as Real
    };
    let delaunay = share(&|a, b| is_delaunay(&centres, a, b));
    let inside = share(&|a, b| {
        let x = 0.5 * (centres[a][0] + centres[b][0]);
        let y = 0.5 * (centres[a][1] + centres[b][1]);
        (0.5..=1.0).contains(&(x * x + y * y).sqrt())
    });
    (ratio, delaunay, inside, d.components(), k)
}

#[test]
fn on_a_ring_the_seeds_forgetting_quantises_within_15_percent_of_kmeans_with_delaunay_edges() {
    let (ratio, delaunay, inside, components, k) = ring_measures(Forgetting::BmuRow);
    assert_eq!(k, 40);
    assert!(ratio <= 1.15, "quantisation error ratio {ratio}");
    assert!(delaunay >= 0.95, "Delaunay fraction {delaunay}");
    assert!(inside >= 0.98, "midpoints inside {inside}");
    assert_eq!(components, 1);
}

#[test]
fn on_a_ring_mirrored_forgetting_quantises_within_15_percent_of_kmeans_with_delaunay_edges() {
    let (ratio, delaunay, inside, components, _) = ring_measures(Forgetting::Mirrored);
    assert!(ratio <= 1.15, "quantisation error ratio {ratio}");
    assert!(delaunay >= 0.95, "Delaunay fraction {delaunay}");
    assert!(inside >= 0.98, "midpoints inside {inside}");
    assert_eq!(components, 1);
}

#[test]
fn two_separated_blobs_give_two_components() {
    let mut rng = SeedStreams::new(7).stream("blobs");
    let data: Vec<Vec<Real>> = (0..6000)
        .map(|i| {
            let cx = if i % 2 == 0 { -3.0 } else { 3.0 };
            vec![cx + rng.random::<Real>() - 0.5, rng.random::<Real>() - 0.5]
        })
        .collect();
    let d = train(&data, 20, 2, Forgetting::Mirrored);
    assert_eq!(d.components(), 2, "edges {:?}", d.edges());
}

#[test]
fn the_same_seed_gives_the_same_map() {
    let data = ring(2000, &mut SeedStreams::new(1).stream("ring/data"));
    assert_eq!(
        train(&data, 20, 1, Forgetting::BmuRow),
        train(&data, 20, 1, Forgetting::BmuRow)
    );
}

#[test]
fn with_the_seeds_forgetting_a_unit_stranded_between_two_blobs_keeps_them_linked() {
    // Documents a limit of the non-symmetric rule: a unit inserted in the
    // gap early on never wins again, so its own links are never forgotten.
    let mut rng = SeedStreams::new(7).stream("blobs");
    let data: Vec<Vec<Real>> = (0..6000)
        .map(|i| {
            let cx = if i % 2 == 0 { -3.0 } else { 3.0 };
            vec![cx + rng.random::<Real>() - 0.5, rng.random::<Real>() - 0.5]
        })
        .collect();
    let d = train(&data, 20, 2, Forgetting::BmuRow);
    let stranded = (0..d.len()).filter(|&i| d.centre(i)[0].abs() < 2.0).count();
    assert!(stranded >= 1);
    assert_eq!(d.components(), 1);
}
