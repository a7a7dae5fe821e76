//! The replay page: a run's recorded steps as a self-contained HTML page.
//!
//! What is replayed, by the files the run folder holds:
//!
//! | family | files | robots | colour | sensors | marks |
//! |---|---|---|---|---|---|
//! | trials (animat) | `steps.csv` (else `trajectories.csv`: positions only) | one per controller | the classifier that acted | the four sector detectors, lit when their bit is 1 | — |
//! | `[dlcs]` | `steps.csv` (else `trajectories.csv`) | one per agent | the classifier that acted | the same | a classifier message taken into an agent's rule list |
//! | `[navigation]` course | `track.csv` + `course_steps.csv` | one per condition (seed 0) | the layer in control | the five sonar beams at their recorded range | bumper contacts |
//! | `[navigation]` caves | `cave_paths.csv` | one per controller (map 0) | the behaviour (or LCS action) that dominated | — | — |
//!
//! Frame `j` of the page is recorded step `steps[j]`; without decimation
//! (`stride` 1) the page has one frame per recorded row of the longest
//! robot, and a robot that finished earlier stays at its last row. Runs
//! with more than [`MAX_ROBOT_FRAMES`] robot-frames keep every `stride`-th
//! step (and the last).
//!
//! The world view maps to the canvas as
//! `s = min((W − 2m)/(x1 − x0), (H − 2m)/(y1 − y0))`,
//! `px = m + ((W − 2m) − s·(x1 − x0))/2 + s·(x − x0)`,
//! `py = H − (m + ((H − 2m) − s·(y1 − y0))/2 + s·(y − y0))`, with the
//! canvas `W × H` and margin `m` of the page's data (`canvas`, `margin`)
//! and `view = [x0, y0, x1, y1]`.

use crate::csv::num;
use crate::error::ReplayError;
use crate::html::{esc, script_json};
use crate::run_dir::RunDir;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::path::Path;

/// Most robot-frames a page carries before decimation (about 8 MB of data).
pub const MAX_ROBOT_FRAMES: usize = 100_000;

/// Canvas size (CSS pixels) and margin of the replay page.
pub const CANVAS: (u32, u32, u32) = (800, 600, 20);

const PALETTE: [&str; 12] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
    "#bcbd22", "#7f7f7f", "#393b79", "#637939",
];
const ROBOT_COLOURS: [&str; 8] = [
    "#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#008080", "#9a6324", "#800000",
];

/// What to replay: `None` takes the first recorded repetition and trial,
/// and every controller (or mode, condition).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Selection {
    /// Repetition as written in the run's CSV (0-based).
    pub rep: Option<usize>,
    /// Trial as written in the run's CSV (trials family: 1-based; `[dlcs]`: 0-based).
    pub trial: Option<usize>,
    /// Controller (trials), mode (`[dlcs]`: `dlcs`, `lcs`, `dlcs_faulty`; default `dlcs`)
    /// or condition (`[navigation]`).
    pub controller: Option<String>,
}

/// A replay, ready to be written as a page.
#[derive(Debug, Clone)]
pub struct Replay {
    /// The page's data (embedded as JSON).
    pub data: Value,
    /// Frames of the page.
    pub frames: usize,
    /// Every `stride`-th recorded step is a frame (1: every step).
    pub stride: usize,
    /// Robots drawn.
    pub robots: usize,
}

/// One robot's recorded steps.
#[derive(Default)]
struct Track {
    name: String,
    radius: f64,
    x: Vec<f64>,
    y: Vec<f64>,
    th: Vec<Option<f64>>,
    key: Vec<Option<String>>,
    fields: Vec<(String, Vec<String>)>,
    sense: Vec<Vec<f64>>,
    marks: Vec<(usize, String)>,
}

impl Track {
    fn new(name: &str, radius: f64, fields: &[&str]) -> Track {
        Track {
            name: name.to_string(),
            radius,
            fields: fields.iter().map(|f| (f.to_string(), Vec::new())).collect(),
            ..Track::default()
        }
    }
    fn len(&self) -> usize {
        self.x.len()
    }
}

/// The replay of a run folder.
pub fn build_replay(run: &RunDir, sel: &Selection) -> Result<Replay, ReplayError> {
    let world = run.world.clone().unwrap_or_else(|| json!({}));
    let task = world["task"].as_str().unwrap_or("").to_string();
    let trace_file = world["trace"]["file"].as_str().map(str::to_string);
    let (tracks, legend_title, fixed_legend, episode) = if let Some(f) = trace_file {
        if !run.path.join(&f).is_file() {
            return Err(ReplayError::NoTrajectories {
                path: run.path.clone(),
                why: format!("world.json names {f}, which is missing"),
            });
        }
        traced(run, sel, &world, &f)?
    } else if run.path.join("track.csv").is_file() {
        course(run, sel, &world)?
    } else if run.path.join("cave_paths.csv").is_file() {
        cave(run, sel, &world)?
    } else if run.path.join("steps.csv").is_file() || run.path.join("trajectories.csv").is_file() {
        animat(run, sel, &world)?
    } else {
        let why = if task.is_empty() {
            "no steps.csv, trajectories.csv, track.csv or cave_paths.csv".to_string()
        } else {
            format!("the `{task}` world has no recorded steps")
        };
        return Err(ReplayError::NoTrajectories {
            path: run.path.clone(),
            why,
        });
    };
    Ok(assemble(
        run,
        &world,
        tracks,
        legend_title,
        fixed_legend,
        episode,
    ))
}

type Built = (Vec<Track>, &'static str, Vec<String>, Option<String>);

fn no_rows(run: &RunDir, file: &str) -> ReplayError {
    ReplayError::NoTrajectories {
        path: run.path.clone(),
        why: format!("{file} has no rows (scenario.trajectory_reps = 0?)"),
    }
}

fn pick<T: Clone + PartialEq + std::fmt::Display>(
    run: &RunDir,
    what: &str,
    want: Option<T>,
    have: &[T],
) -> Result<Vec<T>, ReplayError> {
    match want {
        None => Ok(have.to_vec()),
        Some(w) if have.contains(&w) => Ok(vec![w]),
        Some(w) => Err(ReplayError::NoSuchSelection {
            path: run.path.clone(),
            what: format!("{what} {w}"),
            available: have
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", "),
        }),
    }
}

fn uniq<T: PartialEq + Clone>(xs: impl Iterator<Item = T>) -> Vec<T> {
    let mut v: Vec<T> = Vec::new();
    for x in xs {
        if !v.contains(&x) {
            v.push(x);
        }
    }
    v
}

fn cell(row: &[String], i: usize) -> &str {
    row.get(i).map_or("", String::as_str)
}

fn usize_of(p: &Path, s: &str) -> Result<usize, ReplayError> {
    s.parse().map_err(|_| ReplayError::BadFile {
        path: p.to_path_buf(),
        why: format!("`{s}` is not a count"),
    })
}

/// The track among `tracks` (one per `chosen` condition) of row `r`'s
/// condition (column `ic`) with the row's position (columns `ix`, `iy`;
/// an empty cell is NaN) appended; `None` for a condition not chosen. The
/// row's step (column `is`) must be the track's next.
fn next_position<'t>(
    p: &Path,
    r: &[String],
    chosen: &[String],
    tracks: &'t mut [Track],
    (ic, is, ix, iy): (usize, usize, usize, usize),
) -> Result<Option<&'t mut Track>, ReplayError> {
    let Some(k) = chosen.iter().position(|c| c == cell(r, ic)) else {
        return Ok(None);
    };
    let tr = &mut tracks[k];
    let step = usize_of(p, cell(r, is))?;
    if step != tr.len() {
        return Err(ReplayError::BadFile {
            path: p.to_path_buf(),
            why: format!("{}: step {step} follows {} steps", tr.name, tr.len()),
        });
    }
    tr.x.push(num(p, cell(r, ix))?.unwrap_or(f64::NAN));
    tr.y.push(num(p, cell(r, iy))?.unwrap_or(f64::NAN));
    Ok(Some(tr))
}

/// Trials (animat) and `[dlcs]`: `steps.csv`, else `trajectories.csv`.
fn animat(run: &RunDir, sel: &Selection, world: &Value) -> Result<Built, ReplayError> {
    let (file, (p, t)) = match run.table("steps.csv")? {
        Some(x) => ("steps.csv", x),
        None => match run.table("trajectories.csv")? {
            Some(x) => ("trajectories.csv", x),
            None => unreachable!("checked by the caller"),
        },
    };
    if t.rows.is_empty() {
        return Err(no_rows(run, file));
    }
    let dlcs = t.has("mode");
    let who = t.idx(&p, if dlcs { "mode" } else { "controller" })?;
    let (ir, it, is) = (t.idx(&p, "rep")?, t.idx(&p, "trial")?, t.idx(&p, "step")?);
    let (ix, iy) = (t.idx(&p, "x")?, t.idx(&p, "y")?);
    let ia = if dlcs {
        Some(t.idx(&p, "agent")?)
    } else {
        None
    };
    let full = t.has("theta");
    let col = |c: &str| if full { t.idx(&p, c).ok() } else { None };
    let (ith, ibits) = (col("theta"), [col("s3"), col("s2"), col("s1"), col("s0")]);
    let (il, irw, ipay, irule, iacc) = (
        col("left"),
        col("right"),
        col("payoff"),
        col("rule"),
        col("accepted_classifiers"),
    );
    // The choice: which controllers (modes) of which repetition and trial.
    let whos = uniq(t.rows.iter().map(|r| cell(r, who).to_string()));
    let chosen_who: Vec<String> = if dlcs && sel.controller.is_none() {
        vec![if whos.iter().any(|w| w == "dlcs") {
            "dlcs".to_string()
        } else {
            whos[0].clone()
        }]
    } else {
        pick(
            run,
            if dlcs { "mode" } else { "controller" },
            sel.controller.clone(),
            &whos,
        )?
    };
    let rows: Vec<&Vec<String>> = t
        .rows
        .iter()
        .filter(|r| chosen_who.iter().any(|w| w == cell(r, who)))
        .collect();
    let reps = uniq(
        rows.iter()
            .map(|r| usize_of(&p, cell(r, ir)))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter(),
    );
    let rep = pick(run, "repetition", sel.rep, &reps)?[0];
    let trials = uniq(
        rows.iter()
            .filter(|r| cell(r, ir) == rep.to_string())
            .map(|r| usize_of(&p, cell(r, it)))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter(),
    );
    let trial = pick(run, "trial", sel.trial, &trials)?[0];
    let radius = world["robots"][0]["body"]["radius"].as_f64().unwrap_or(1.0);
    let mut tracks: BTreeMap<(usize, usize), Track> = BTreeMap::new();
    let fields: &[&str] = if full {
        &[
            "sensed s3 s2 s1 s0",
            "treads L R",
            "payoff",
            "rule that acted",
        ]
    } else {
        &[]
    };
    for r in rows
        .iter()
        .filter(|r| cell(r, ir) == rep.to_string() && cell(r, it) == trial.to_string())
    {
        let w = chosen_who
            .iter()
            .position(|w| w == cell(r, who))
            .unwrap_or(0);
        let agent = match ia {
            Some(i) => usize_of(&p, cell(r, i))?,
            None => 0,
        };
        let name = match (dlcs, chosen_who.len()) {
            (true, 1) => format!("agent-{agent}"),
            (true, _) => format!("{} agent-{agent}", cell(r, who)),
            _ => cell(r, who).to_string(),
        };
        let tr = tracks
            .entry((w, agent))
            .or_insert_with(|| Track::new(&name, radius, fields));
        let step = usize_of(&p, cell(r, is))?;
        if step != tr.len() {
            return Err(ReplayError::BadFile {
                path: p.clone(),
                why: format!("{name}: step {step} follows {} steps", tr.len()),
            });
        }
        let n = |i: Option<usize>| -> Result<Option<f64>, ReplayError> {
            match i {
                Some(i) => num(&p, cell(r, i)),
                None => Ok(None),
            }
        };
        tr.x.push(num(&p, cell(r, ix))?.unwrap_or(f64::NAN));
        tr.y.push(num(&p, cell(r, iy))?.unwrap_or(f64::NAN));
        tr.th.push(n(ith)?);
        if full {
            let bits: Vec<f64> = ibits
                .iter()
                .map(|&i| n(i).map(|v| v.unwrap_or(0.0)))
                .collect::<Result<_, _>>()?;
            let s: String = bits
                .iter()
                .map(|&b| if b > 0.5 { '1' } else { '0' })
                .collect();
            let act = match (n(il)?, n(irw)?) {
                (Some(l), Some(rw)) => format!("{}{}", l as u8, rw as u8),
                _ => String::new(),
            };
            let pay = n(ipay)?.map(|v| v.to_string()).unwrap_or_default();
            let rule = irule.map(|i| cell(r, i).to_string()).unwrap_or_default();
            tr.fields[0].1.push(s);
            tr.fields[1].1.push(act);
            tr.fields[2].1.push(pay);
            tr.fields[3].1.push(rule.clone());
            tr.key.push((!rule.is_empty()).then_some(rule));
            tr.sense.push(bits);
            if let Some(acc) = n(iacc)?
                && acc > 0.0
            {
                tr.marks.push((
                    step,
                    format!("{name} took {acc} classifier message(s) into its rules"),
                ));
            }
        }
    }
    if tracks.is_empty() {
        return Err(no_rows(run, file));
    }
    let episode = format!(
        "{} {}, repetition {rep}, trial {trial}",
        if dlcs { "mode" } else { "controllers" },
        chosen_who.join(", ")
    );
    Ok((
        tracks.into_values().collect(),
        "acting rule",
        Vec::new(),
        Some(episode),
    ))
}

/// A family whose `world.json` names its per-step file (`trace`): columns
/// `<who>,rep,trial,step,x,y,theta` and any others, shown in the panel;
/// `trace.sense` names the columns that light `sensors`, in order.
fn traced(run: &RunDir, sel: &Selection, world: &Value, file: &str) -> Result<Built, ReplayError> {
    let Some((p, t)) = run.table(file)? else {
        unreachable!("checked by the caller")
    };
    if t.rows.is_empty() {
        return Err(no_rows(run, file));
    }
    // No robot column: one robot, named by world.json.
    let who_col = world["trace"]["who"].as_str();
    let robot = world["robots"][0]["name"]
        .as_str()
        .unwrap_or("robot")
        .to_string();
    let iw = who_col.map(|c| t.idx(&p, c)).transpose()?;
    let who_of = |r: &[String]| match iw {
        Some(i) => cell(r, i).to_string(),
        None => robot.clone(),
    };
    let who_col = who_col.unwrap_or("robot");
    let (ir, it, is) = (t.idx(&p, "rep")?, t.idx(&p, "trial")?, t.idx(&p, "step")?);
    let (ix, iy, ith) = (t.idx(&p, "x")?, t.idx(&p, "y")?, t.idx(&p, "theta")?);
    let sense: Vec<usize> = world["trace"]["sense"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
        .map(|c| t.idx(&p, c))
        .collect::<Result<_, _>>()?;
    let mut names: Vec<(usize, String)> = t
        .names()
        .into_iter()
        .filter(|(i, _)| {
            ![
                iw,
                Some(ir),
                Some(it),
                Some(is),
                Some(ix),
                Some(iy),
                Some(ith),
            ]
            .contains(&Some(*i))
        })
        .collect();
    names.sort();
    let whos = uniq(t.rows.iter().map(|r| who_of(r)));
    let chosen = pick(run, who_col, sel.controller.clone(), &whos)?;
    let reps = uniq(t.rows.iter().map(|r| cell(r, ir).to_string()));
    let rep = pick(run, "repetition", sel.rep.map(|r| r.to_string()), &reps)?[0].clone();
    let trials = uniq(
        t.rows
            .iter()
            .filter(|r| cell(r, ir) == rep)
            .map(|r| cell(r, it).to_string()),
    );
    let trial = pick(run, "trial", sel.trial.map(|r| r.to_string()), &trials)?[0].clone();
    let radius = world["robots"][0]["body"]["radius"].as_f64().unwrap_or(0.0);
    let fields: Vec<&str> = names.iter().map(|(_, n)| n.as_str()).collect();
    let mut tracks: Vec<Track> = chosen
        .iter()
        .map(|c| Track::new(c, radius, &fields))
        .collect();
    for r in t
        .rows
        .iter()
        .filter(|r| cell(r, ir) == rep && cell(r, it) == trial)
    {
        let Some(k) = chosen.iter().position(|c| *c == who_of(r)) else {
            continue;
        };
        let tr = &mut tracks[k];
        let step = usize_of(&p, cell(r, is))?;
        if step != tr.len() {
            return Err(ReplayError::BadFile {
                path: p.clone(),
                why: format!("{}: step {step} follows {} steps", tr.name, tr.len()),
            });
        }
        tr.x.push(num(&p, cell(r, ix))?.unwrap_or(f64::NAN));
        tr.y.push(num(&p, cell(r, iy))?.unwrap_or(f64::NAN));
        tr.th.push(num(&p, cell(r, ith))?);
        for (f, (i, _)) in tr.fields.iter_mut().zip(&names) {
            f.1.push(cell(r, *i).to_string());
        }
        if !sense.is_empty() {
            tr.sense.push(
                sense
                    .iter()
                    .map(|&i| num(&p, cell(r, i)).map(|v| v.unwrap_or(f64::NAN)))
                    .collect::<Result<_, _>>()?,
            );
        }
    }
    tracks.retain(|t| t.len() > 0);
    if tracks.is_empty() {
        return Err(no_rows(run, file));
    }
    Ok((
        tracks,
        "",
        Vec::new(),
        Some(format!(
            "{who_col} {}, repetition {rep}, trial {trial}",
            chosen.join(", ")
        )),
    ))
}

/// The course: `track.csv` (+ `course_steps.csv`).
fn course(run: &RunDir, sel: &Selection, world: &Value) -> Result<Built, ReplayError> {
    let Some((p, t)) = run.table("track.csv")? else {
        unreachable!("checked by the caller")
    };
    if t.rows.is_empty() {
        return Err(no_rows(run, "track.csv"));
    }
    if let Some(r) = sel.rep.filter(|&r| r != 0) {
        return Err(ReplayError::NoSuchSelection {
            path: run.path.clone(),
            what: format!("repetition {r}"),
            available: "0 (the course records seed 0 only)".into(),
        });
    }
    let (ic, is, ix, iy, il) = (
        t.idx(&p, "condition")?,
        t.idx(&p, "step")?,
        t.idx(&p, "x")?,
        t.idx(&p, "y")?,
        t.idx(&p, "layer")?,
    );
    let conds = uniq(t.rows.iter().map(|r| cell(r, ic).to_string()));
    let chosen = pick(run, "condition", sel.controller.clone(), &conds)?;
    let steps = run.table("course_steps.csv")?;
    let radius = world["robots"][0]["body"]["radius"]
        .as_f64()
        .unwrap_or(0.55);
    let fields: &[&str] = if steps.is_some() {
        &[
            "layer in control",
            "sonar (m), left first",
            "bumpers L C R",
            "line L R",
            "speed (m/s)",
            "steer (rad)",
        ]
    } else {
        &["layer in control"]
    };
    let mut tracks: Vec<Track> = chosen
        .iter()
        .map(|c| Track::new(c, radius, fields))
        .collect();
    for r in &t.rows {
        let Some(tr) = next_position(&p, r, &chosen, &mut tracks, (ic, is, ix, iy))? else {
            continue;
        };
        let layer = cell(r, il).to_string();
        tr.fields[0].1.push(layer.clone());
        tr.key.push((layer != "none").then_some(layer));
    }
    if let Some((sp, st)) = steps {
        let (c, s, th) = (
            st.idx(&sp, "condition")?,
            st.idx(&sp, "step")?,
            st.idx(&sp, "theta")?,
        );
        let rs: Vec<usize> = (0..5)
            .map(|k| st.idx(&sp, &format!("range_{k}")))
            .collect::<Result<_, _>>()?;
        let bs: Vec<usize> = ["bump_left", "bump_centre", "bump_right"]
            .iter()
            .map(|k| st.idx(&sp, k))
            .collect::<Result<_, _>>()?;
        let ls: Vec<usize> = ["line_left", "line_right"]
            .iter()
            .map(|k| st.idx(&sp, k))
            .collect::<Result<_, _>>()?;
        let (isp, ist) = (st.idx(&sp, "speed")?, st.idx(&sp, "steer")?);
        for r in &st.rows {
            let Some(k) = chosen.iter().position(|x| x == cell(r, c)) else {
                continue;
            };
            let tr = &mut tracks[k];
            let step = usize_of(&sp, cell(r, s))?;
            if step != tr.th.len() || step >= tr.len() {
                return Err(ReplayError::BadFile {
                    path: sp.clone(),
                    why: format!("{}: step {step} does not match track.csv", tr.name),
                });
            }
            tr.th.push(num(&sp, cell(r, th))?);
            let ranges: Vec<f64> = rs
                .iter()
                .map(|&i| num(&sp, cell(r, i)).map(|v| v.unwrap_or(f64::NAN)))
                .collect::<Result<_, _>>()?;
            let join = |ix: &[usize]| ix.iter().map(|&i| cell(r, i)).collect::<String>();
            let bumps = join(&bs);
            tr.fields[1]
                .1
                .push(rs.iter().map(|&i| cell(r, i)).collect::<Vec<_>>().join(" "));
            tr.fields[2].1.push(bumps.clone());
            tr.fields[3].1.push(join(&ls));
            tr.fields[4].1.push(cell(r, isp).to_string());
            tr.fields[5].1.push(cell(r, ist).to_string());
            if bumps.contains('1') {
                tr.marks.push((step, format!("{} bumper contact", tr.name)));
            }
            tr.sense.push(ranges);
        }
        for tr in &tracks {
            if tr.th.len() != tr.len() {
                return Err(ReplayError::BadFile {
                    path: sp.clone(),
                    why: format!("{}: {} rows, track.csv {}", tr.name, tr.th.len(), tr.len()),
                });
            }
        }
    } else {
        for tr in &mut tracks {
            tr.th = vec![None; tr.len()];
        }
    }
    let layers = world["layers"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    Ok((
        tracks,
        "layer in control",
        layers,
        Some(format!("conditions {} on seed 0", chosen.join(", "))),
    ))
}

/// The caves: `cave_paths.csv` (map 0).
fn cave(run: &RunDir, sel: &Selection, world: &Value) -> Result<Built, ReplayError> {
    let Some((p, t)) = run.table("cave_paths.csv")? else {
        unreachable!("checked by the caller")
    };
    if t.rows.is_empty() {
        return Err(no_rows(run, "cave_paths.csv"));
    }
    let (ic, im, is, ix, iy, id) = (
        t.idx(&p, "condition")?,
        t.idx(&p, "map")?,
        t.idx(&p, "step")?,
        t.idx(&p, "x")?,
        t.idx(&p, "y")?,
        t.idx(&p, "dominant")?,
    );
    let maps = uniq(
        t.rows
            .iter()
            .map(|r| usize_of(&p, cell(r, im)))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter(),
    );
    let map = pick(run, "map (repetition)", sel.rep, &maps)?[0];
    let conds = uniq(t.rows.iter().map(|r| cell(r, ic).to_string()));
    let chosen = pick(run, "controller", sel.controller.clone(), &conds)?;
    let radius = world["robots"][0]["body"]["radius"].as_f64().unwrap_or(0.3);
    let mut tracks: Vec<Track> = chosen
        .iter()
        .map(|c| Track::new(c, radius, &["dominant behaviour"]))
        .collect();
    for r in t.rows.iter().filter(|r| cell(r, im) == map.to_string()) {
        let Some(tr) = next_position(&p, r, &chosen, &mut tracks, (ic, is, ix, iy))? else {
            continue;
        };
        tr.th.push(None);
        let d = cell(r, id);
        let label = match (tr.name.as_str(), d) {
            (_, "") => None,
            ("lcs", d) => Some(format!("lcs action {d}")),
            (_, "1") => Some("obstacle avoidance".to_string()),
            (_, _) => Some("goal seeking".to_string()),
        };
        tr.fields[0].1.push(label.clone().unwrap_or_default());
        tr.key.push(label);
    }
    tracks.retain(|t| t.len() > 0);
    if tracks.is_empty() {
        return Err(no_rows(run, "cave_paths.csv"));
    }
    Ok((
        tracks,
        "dominant behaviour",
        Vec::new(),
        Some(format!("map {map}, controllers {}", chosen.join(", "))),
    ))
}

fn assemble(
    run: &RunDir,
    world: &Value,
    tracks: Vec<Track>,
    legend_title: &str,
    fixed_legend: Vec<String>,
    episode: Option<String>,
) -> Replay {
    let n = tracks.iter().map(Track::len).max().unwrap_or(0);
    let total = n * tracks.len();
    let stride = total.div_ceil(MAX_ROBOT_FRAMES).max(1);
    let mut kept: Vec<usize> = (0..n).step_by(stride).collect();
    if n > 0 && kept.last() != Some(&(n - 1)) {
        kept.push(n - 1);
    }
    let frame_of = |step: usize| kept.partition_point(|&g| g < step).min(kept.len() - 1);
    // Legend: the fixed entries (layers) first, then every other key by first use.
    let mut legend: Vec<String> = fixed_legend;
    for t in &tracks {
        for k in t.key.iter().flatten() {
            if !legend.contains(k) {
                legend.push(k.clone());
            }
        }
    }
    // Per-episode geometry (course bales, cave rocks) of the robots shown.
    let mut shapes: Vec<Value> = world["shapes"].as_array().cloned().unwrap_or_default();
    let mut goals: Vec<Value> = world["goals"].as_array().cloned().unwrap_or_default();
    let mut starts: Vec<Value> = world["starts"].as_array().cloned().unwrap_or_default();
    if let Some(eps) = world["episodes"].as_array() {
        let names: Vec<&str> = tracks.iter().map(|t| t.name.as_str()).collect();
        let mut seen_shapes = false;
        for e in eps {
            if !names.contains(&e["key"].as_str().unwrap_or("")) {
                continue;
            }
            // Episodes of one seed or map share their geometry: draw it once.
            if !seen_shapes {
                shapes.extend(e["shapes"].as_array().cloned().unwrap_or_default());
                goals.extend(e["goals"].as_array().cloned().unwrap_or_default());
                seen_shapes = true;
            }
            starts.extend(e["starts"].as_array().cloned().unwrap_or_default());
        }
    }
    // View: the world's, grown to hold every recorded point.
    let mut view: Vec<f64> = world["view"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default();
    if view.len() != 4 {
        view = vec![f64::MAX, f64::MAX, f64::MIN, f64::MIN];
    }
    let mut grew = false;
    for t in &tracks {
        for (&x, &y) in t.x.iter().zip(&t.y) {
            if x.is_finite() && y.is_finite() {
                let pad = t.radius;
                if x - pad < view[0] || y - pad < view[1] || x + pad > view[2] || y + pad > view[3]
                {
                    grew = true;
                }
                view[0] = view[0].min(x - pad);
                view[1] = view[1].min(y - pad);
                view[2] = view[2].max(x + pad);
                view[3] = view[3].max(y + pad);
            }
        }
    }
    if grew {
        let m = 0.05 * (view[2] - view[0]).max(view[3] - view[1]).max(1e-9);
        view = vec![view[0] - m, view[1] - m, view[2] + m, view[3] + m];
    }
    let mut marks = Vec::new();
    let robots: Vec<Value> = tracks
        .iter()
        .enumerate()
        .map(|(ri, t)| {
            let last = t.len().saturating_sub(1);
            let at = |g: usize| g.min(last);
            let xs: Vec<Value> = kept.iter().map(|&g| json!(t.x[at(g)])).collect();
            let ys: Vec<Value> = kept.iter().map(|&g| json!(t.y[at(g)])).collect();
            let has_th = t.th.iter().any(Option::is_some);
            let ths: Value = if has_th {
                kept.iter().map(|&g| json!(t.th[at(g)])).collect()
            } else {
                Value::Null
            };
            let keys: Value = if t.key.is_empty() {
                Value::Null
            } else {
                kept.iter()
                    .map(|&g| match &t.key[at(g)] {
                        Some(k) => json!(legend.iter().position(|l| l == k)),
                        None => json!(-1),
                    })
                    .collect()
            };
            let sense: Value = if t.sense.is_empty() {
                Value::Null
            } else {
                kept.iter().map(|&g| json!(t.sense[at(g)])).collect()
            };
            let fields: Vec<Value> = t
                .fields
                .iter()
                .filter(|(_, v)| !v.is_empty())
                .map(|(name, v)| {
                    json!({"name": name, "values": kept.iter().map(|&g| v[at(g)].as_str()).collect::<Vec<_>>()})
                })
                .collect();
            for (step, text) in &t.marks {
                marks.push(json!({"frame": frame_of(*step), "step": step, "robot": ri, "text": text}));
            }
            json!({
                "name": t.name,
                "colour": ROBOT_COLOURS[ri % ROBOT_COLOURS.len()],
                "radius": t.radius,
                "rows": t.len(),
                "x": xs, "y": ys, "th": ths, "key": keys, "sense": sense, "fields": fields,
            })
        })
        .collect();
    let (w, h, m) = CANVAS;
    let scenario = run.scenario();
    let data = json!({
        "format": "armyant-replay v1",
        "title": format!("{scenario} — {}", run.id()),
        "scenario": scenario,
        "run": run.id(),
        "description": run.description(),
        "episode": episode,
        "family": world["family"],
        "task": world["task"],
        "units": world["units"],
        "canvas": [w, h],
        "margin": m,
        "view": view,
        "bounds": world["bounds"],
        "shapes": shapes,
        "goals": goals,
        "starts": starts,
        "lane": world["lane"],
        "arena": world["arena"],
        "beacons": world["beacons"].as_array().cloned().unwrap_or_default(),
        "sensors": world["sensors"].as_array().cloned().unwrap_or_default(),
        "body": world["robots"][0]["body"],
        "frames": kept.len(),
        "steps": kept,
        "stride": stride,
        "legend_title": legend_title,
        "legend": legend.iter().enumerate().map(|(i, l)| json!({"label": l, "colour": PALETTE[i % PALETTE.len()]})).collect::<Vec<_>>(),
        "robots": robots,
        "marks": marks,
        "world_json": run.world.is_some(),
    });
    Replay {
        frames: kept.len(),
        stride,
        robots: tracks.len(),
        data,
    }
}

const TEMPLATE: &str = include_str!("../templates/replay.html");
const STYLE: &str = include_str!("../templates/replay.css");
const SCRIPT: &str = include_str!("../templates/replay.js");

/// The self-contained replay page.
pub fn replay_html(r: &Replay) -> String {
    let title = r.data["title"].as_str().unwrap_or("replay");
    TEMPLATE
        .replace("{{TITLE}}", &esc(title))
        .replace("{{STYLE}}", STYLE)
        .replace("{{SCRIPT}}", SCRIPT)
        .replace("{{DATA}}", &script_json(&r.data))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fmt::Write as _;

    /// A minimal trials run folder: `rows` recorded steps for each controller.
    fn run_folder(dir: &Path, controllers: &[&str], rows: usize) -> RunDir {
        std::fs::write(dir.join("meta.json"), r#"{"scenario": "t", "seed": 1}"#).unwrap();
        std::fs::write(dir.join("summary.json"), r#"{"metrics": {}}"#).unwrap();
        std::fs::write(
            dir.join("world.json"),
            r#"{"family": "trials", "task": "animat", "view": [0, 0, 10, 10],
                "shapes": [{"type": "circle", "x": 5, "y": 5, "radius": 1}],
                "robots": [{"name": "a", "body": {"kind": "disc", "radius": 0.5}}]}"#,
        )
        .unwrap();
        let mut s = String::from(
            "controller,rep,trial,step,x,y,theta,s3,s2,s1,s0,left,right,payoff,rule_index,rule\n",
        );
        for c in controllers {
            for k in 0..rows {
                let (x, y) = (k as f64 * 0.001, 1.0);
                if k == 0 {
                    let _ = writeln!(s, "{c},0,1,0,{x},{y},0,0,0,0,0,,,,,");
                } else {
                    let _ = writeln!(s, "{c},0,1,{k},{x},{y},0,1,0,0,1,1,1,0.5,2,01#### : 11##11");
                }
            }
        }
        std::fs::write(dir.join("steps.csv"), s).unwrap();
        RunDir::open(dir).unwrap()
    }

    #[test]
    fn one_frame_per_recorded_row_and_robot_per_controller() {
        let d = tempfile::tempdir().unwrap();
        let run = run_folder(d.path(), &["a", "b"], 7);
        let r = build_replay(&run, &Selection::default()).unwrap();
        assert_eq!((r.frames, r.stride, r.robots), (7, 1, 2));
        assert_eq!(r.data["robots"][1]["name"], "b");
        assert_eq!(r.data["robots"][0]["x"][3], json!(0.003));
        assert_eq!(r.data["legend"][0]["label"], "01#### : 11##11");
        assert_eq!(r.data["robots"][0]["key"][0], json!(-1));
        assert_eq!(r.data["robots"][0]["key"][1], json!(0));
        let one = Selection {
            controller: Some("b".into()),
            ..Selection::default()
        };
        assert_eq!(build_replay(&run, &one).unwrap().robots, 1);
        let html = replay_html(&r);
        assert!(html.contains("armyant-replay v1") && !html.contains("{{"));
    }

    #[test]
    fn large_runs_are_decimated_keeping_the_last_step() {
        let d = tempfile::tempdir().unwrap();
        let n = MAX_ROBOT_FRAMES + 10;
        let run = run_folder(d.path(), &["a"], n);
        let r = build_replay(&run, &Selection::default()).unwrap();
        assert_eq!(r.stride, 2);
        let steps = r.data["steps"].as_array().unwrap();
        assert_eq!(steps.len(), r.frames);
        assert_eq!(steps.last().unwrap(), &json!(n - 1));
        assert!(r.frames * r.robots <= MAX_ROBOT_FRAMES + 1);
    }

    #[test]
    fn selections_that_were_not_recorded_are_refused() {
        let d = tempfile::tempdir().unwrap();
        let run = run_folder(d.path(), &["a"], 3);
        for sel in [
            Selection {
                controller: Some("zz".into()),
                ..Selection::default()
            },
            Selection {
                rep: Some(4),
                ..Selection::default()
            },
            Selection {
                trial: Some(9),
                ..Selection::default()
            },
        ] {
            let e = build_replay(&run, &sel).unwrap_err();
            assert!(matches!(e, ReplayError::NoSuchSelection { .. }), "{e}");
            assert!(e.is_bad_input());
        }
    }

    #[test]
    fn a_folder_without_recorded_steps_has_no_trajectories() {
        let d = tempfile::tempdir().unwrap();
        assert!(matches!(
            RunDir::open(d.path()).unwrap_err(),
            ReplayError::NotARun(_)
        ));
        let run = run_folder(d.path(), &["a"], 0);
        assert!(matches!(
            build_replay(&run, &Selection::default()).unwrap_err(),
            ReplayError::NoTrajectories { .. }
        ));
        std::fs::remove_file(d.path().join("steps.csv")).unwrap();
        assert!(matches!(
            build_replay(&run, &Selection::default()).unwrap_err(),
            ReplayError::NoTrajectories { .. }
        ));
    }

    #[test]
    fn steps_out_of_order_are_a_bad_file() {
        let d = tempfile::tempdir().unwrap();
        let run = run_folder(d.path(), &["a"], 3);
        let text = std::fs::read_to_string(d.path().join("steps.csv")).unwrap();
        let broken: Vec<&str> = text
            .lines()
            .filter(|l| !l.starts_with("a,0,1,1,"))
            .collect();
        std::fs::write(d.path().join("steps.csv"), broken.join("\n")).unwrap();
        assert!(matches!(
            build_replay(&run, &Selection::default()).unwrap_err(),
            ReplayError::BadFile { .. }
        ));
    }
}
