//! `task = "ring"`: the unsupervised checks of the DCS itself (issue 8
//! item 5, `dcs-notes.md` §1.5). Per seed: `points` points on the ring
//! `0.5 ≤ r ≤ 1`, a map of `units_max` units trained with the seed's
//! non-symmetric (bmu-row) forgetting, measured against k-means with the
//! same unit count; then the same number of points in two separated blobs,
//! trained with both forgetting rules, counting components.
//!
//! Randomness: `SeedStreams::new(seed).child("rep-<r>")`, streams
//! `ring/data`, `ring/kmeans`, `blobs/data`.

use crate::recorded::{Recorded, doc_table};
use crate::run::{ExperimentError, RunCtx, run_seed};
use crate::stats::mean;
use armyant_core::{Real, SeedStreams};
use armyant_dcs::Forgetting;
use armyant_dcs::quality::{
    CheckParams, RING_INNER, RING_OUTER, blobs, ring, ring_check, train_unsupervised,
};
use armyant_plot::{GraphPlot, PlotError};
use armyant_scenario::Scenario;
use armyant_scenario::family::dcs::DcsConfig;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Ring points drawn in the figure (a sample keeps the SVG small).
const DRAWN_POINTS: usize = 2000;
/// Units of the blob maps (10 per blob).
const BLOB_UNITS: usize = 20;
/// Passes over the blob data (plus the slow pass).
const BLOB_PASSES: usize = 2;

/// One seed's measures.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RingRep {
    /// DCS quantisation error on the ring data.
    pub msqe: Real,
    /// k-means' with the same unit count.
    pub kmeans_msqe: Real,
    /// Share of the map's edges that are Delaunay edges.
    pub delaunay_fraction: Real,
    /// Share of edge midpoints inside the ring.
    pub midpoints_inside: Real,
    /// Components of the ring map.
    pub components: usize,
    /// Units of the ring map.
    pub units: usize,
    /// Components of the blob map with mirrored forgetting.
    pub blobs_components: usize,
    /// Components of the blob map with the seed's bmu-row forgetting.
    pub blobs_components_bmu_row: usize,
    /// Ring-map centres.
    pub centres: Vec<(Real, Real)>,
    /// Ring-map edges.
    pub edges: Vec<(usize, usize)>,
    /// A sample of the ring data.
    pub sample: Vec<(Real, Real)>,
}

/// What a `task = "ring"` run recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct RingRecord {
    /// Per seed.
    pub reps: Vec<RingRep>,
}

fn rep(config: &DcsConfig, points: usize, streams: &SeedStreams) -> RingRep {
    // Every setting was range-checked by armyant-scenario (≥ 2 points and
    // units, steps in [0, 1]).
    const VALID: &str = "validated DCS check settings";
    let data = ring(points, &mut streams.stream("ring/data"));
    let mut p = CheckParams::new(config.units_max, Forgetting::BmuRow);
    p.eps = (config.eps_bmu, config.eps_neighbour);
    let c = ring_check(&data, &p, &mut streams.stream("ring/kmeans")).expect(VALID);
    let blob_data = blobs(points, &mut streams.stream("blobs/data"));
    let blob = |forgetting| {
        let mut q = CheckParams::new(BLOB_UNITS.min(config.units_max), forgetting);
        q.passes = BLOB_PASSES;
        q.eps = p.eps;
        train_unsupervised(&blob_data, &q)
            .expect(VALID)
            .components()
    };
    let blobs_components = blob(Forgetting::Mirrored);
    let blobs_components_bmu_row = blob(Forgetting::BmuRow);
    let step = (data.len() / DRAWN_POINTS).max(1);
    RingRep {
        msqe: c.msqe,
        kmeans_msqe: c.kmeans_msqe,
        delaunay_fraction: c.delaunay_fraction,
        midpoints_inside: c.midpoints_inside,
        components: c.components,
        units: c.map.len(),
        blobs_components,
        blobs_components_bmu_row,
        centres: (0..c.map.len())
            .map(|i| (c.map.centre(i)[0], c.map.centre(i)[1]))
            .collect(),
        edges: c.map.edges(),
        sample: data.iter().step_by(step).map(|x| (x[0], x[1])).collect(),
    }
}

/// Runs the ring and blob checks, one per seed.
pub fn run(
    ctx: &RunCtx<'_>,
    config: &DcsConfig,
    points: usize,
) -> Result<RingRecord, ExperimentError> {
    let (scenario, opts) = (ctx.scenario, ctx.opts);
    let streams = SeedStreams::new(run_seed(scenario, opts));
    let reps: Vec<usize> = (0..scenario.seeds).collect();
    let reps = ctx.par_map(&reps, |&r| {
        Ok(rep(config, points, &streams.child(&format!("rep-{r}"))))
    })?;
    Ok(RingRecord { reps })
}

/// What each metric of a [`RingRecord`] means: `metric | meaning`, one a line.
const RING_RECORD_DOCS: &str = r#"
gng.quantisation_error_ratio | ring: the DCS's mean squared quantisation error over k-means' (same unit count, k-means++, best of 2), mean over seeds; issue bar ≤ 1.15
gng.delaunay_fraction | ring: share of the map's edges that are Delaunay edges of its centres, mean over seeds; bar ≥ 0.95
gng.midpoints_inside | ring: share of edge midpoints inside the ring 0.5 ≤ r ≤ 1, mean over seeds; bar ≥ 0.98
gng.components | ring: connected components of the map, largest over seeds; bar 1
gng.units | ring: units of the map, mean over seeds
gng.blobs_components | two separated blobs, mirrored forgetting: components, smallest over seeds; bar 2
gng.blobs_components_bmu_row | two blobs, the seed's bmu-row forgetting: components, smallest over seeds (a unit stranded between the blobs keeps its links, so 1 is expected)
"#;

impl Recorded for RingRecord {
    fn summary(&self) -> BTreeMap<String, Real> {
        let r = &self.reps;
        let mut m = BTreeMap::new();
        let mut put = |k: &str, v: Real| {
            m.insert(k.to_string(), v);
        };
        put(
            "gng.quantisation_error_ratio",
            mean(r.iter().map(|x| x.msqe / x.kmeans_msqe)),
        );
        put(
            "gng.delaunay_fraction",
            mean(r.iter().map(|x| x.delaunay_fraction)),
        );
        put(
            "gng.midpoints_inside",
            mean(r.iter().map(|x| x.midpoints_inside)),
        );
        put(
            "gng.components",
            r.iter().map(|x| x.components).max().unwrap_or(0) as Real,
        );
        put("gng.units", mean(r.iter().map(|x| x.units as Real)));
        put(
            "gng.blobs_components",
            r.iter().map(|x| x.blobs_components).min().unwrap_or(0) as Real,
        );
        put(
            "gng.blobs_components_bmu_row",
            r.iter()
                .map(|x| x.blobs_components_bmu_row)
                .min()
                .unwrap_or(0) as Real,
        );
        m.retain(|_, v| !v.is_nan()); // undefined (no data): left out; overflow (±inf) is kept and written as `non_finite` (output::summary_json)
        m
    }

    fn metric_docs(&self) -> Vec<(&'static str, &'static str)> {
        doc_table(RING_RECORD_DOCS)
    }

    fn files(&self) -> Vec<(String, Vec<u8>)> {
        let mut csv = String::from(
            "rep,units,msqe,kmeans_msqe,delaunay_fraction,midpoints_inside,components,blobs_components,blobs_components_bmu_row\n",
        );
        for (i, r) in self.reps.iter().enumerate() {
            let _ = writeln!(
                csv,
                "{i},{},{:.6e},{:.6e},{:.6},{:.6},{},{},{}",
                r.units,
                r.msqe,
                r.kmeans_msqe,
                r.delaunay_fraction,
                r.midpoints_inside,
                r.components,
                r.blobs_components,
                r.blobs_components_bmu_row
            );
        }
        let mut map = String::from("rep,kind,a,b,x,y\n");
        for (i, r) in self.reps.iter().enumerate() {
            for (k, (x, y)) in r.centres.iter().enumerate() {
                let _ = writeln!(map, "{i},unit,{k},,{x:.6},{y:.6}");
            }
            for (a, b) in &r.edges {
                let _ = writeln!(map, "{i},edge,{a},{b},,");
            }
        }
        vec![
            ("metrics.csv".to_string(), csv.into_bytes()),
            ("map.csv".to_string(), map.into_bytes()),
        ]
    }

    fn render(&self, _scenario: &Scenario, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
        let Some(r) = self.reps.first() else {
            return Ok(Vec::new());
        };
        let fig = GraphPlot {
            title: format!(
                "DCS on a ring (seed 0): {} units, QE {:.2}× k-means, {:.0} % Delaunay edges",
                r.units,
                r.msqe / r.kmeans_msqe,
                100.0 * r.delaunay_fraction
            ),
            points: r.sample.clone(),
            circles: vec![(0.0, 0.0, RING_INNER), (0.0, 0.0, RING_OUTER)],
            nodes: r.centres.clone(),
            edges: r.edges.clone(),
        };
        armyant_plot::graph(&fig, dir, "ring_graph")
    }
}
