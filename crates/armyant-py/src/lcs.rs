//! The strength-based LCS and QLCS (armyant-lcs `LcsLearner`, any
//! `CreditParams` / `DiscoveryParams`) as the engine of `armyant.LCS`.

use armyant_core::Rng;
use armyant_lcs::{CreditParams, DiscoveryParams, LcsLearner, LcsParams, Learner, Selection};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rand::SeedableRng;

fn bad(what: &str, e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{what}: {e}"))
}

fn poisoned() -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err("the LCS panicked earlier and is unusable")
}

/// One classifier system over bit inputs.
#[pyclass(module = "armyant._native")]
pub struct LcsCore {
    // A Mutex only to make the class `Sync` (the credit and discovery
    // schemes are `Send` trait objects); every access has `&mut self`
    // or holds the GIL.
    learner: std::sync::Mutex<LcsLearner>,
    rng: Rng,
    pending: bool,
}

fn bools(bits: &[u8], n: usize) -> PyResult<Vec<bool>> {
    if bits.len() != n {
        return Err(PyValueError::new_err(format!(
            "{} observation bits, but this LCS was built for {n}",
            bits.len()
        )));
    }
    if bits.iter().any(|&b| b > 1) {
        return Err(PyValueError::new_err("observation bits must be 0 or 1"));
    }
    Ok(bits.iter().map(|&b| b == 1).collect())
}

#[pymethods]
impl LcsCore {
    /// `table`: the complete rule table (one rule per input–action pair)
    /// with `params`' `initial_strength` and `selection`; else
    /// `params.population` random rules.
    #[new]
    #[allow(clippy::too_many_arguments)]
    fn new(
        input_bits: usize,
        action_bits: usize,
        params_json: &str,
        credit_json: &str,
        discovery_json: &str,
        table: bool,
        seed: u64,
    ) -> PyResult<Self> {
        let params = crate::params_with_overrides(LcsParams::default(), params_json, "LCS")?;
        let credit: CreditParams =
            serde_json::from_str(credit_json).map_err(|e| bad("credit", e))?;
        let discovery: DiscoveryParams =
            serde_json::from_str(discovery_json).map_err(|e| bad("discovery", e))?;
        let mut rng = Rng::seed_from_u64(seed);
        let learner = if table {
            let selection: Selection = params.selection.clone();
            LcsLearner::table(
                input_bits,
                action_bits,
                credit,
                selection,
                params.initial_strength,
            )
        } else {
            LcsLearner::random(input_bits, action_bits, params, credit, discovery, &mut rng)
        }
        .map_err(|e| bad("lcs", e))?;
        Ok(LcsCore {
            learner: std::sync::Mutex::new(learner),
            rng,
            pending: false,
        })
    }

    /// One decision; follow with `reward`.
    fn act(&mut self, bits: Vec<u8>, explore: bool) -> PyResult<usize> {
        let learner = self.learner.get_mut().map_err(|_| poisoned())?;
        let input = bools(&bits, learner.input_bits())?;
        let a = learner.act(&input, explore, &mut self.rng);
        self.pending = true;
        Ok(a)
    }

    fn reward(&mut self, reward: f64) -> PyResult<()> {
        if !self.pending {
            return Err(PyValueError::new_err("reward() without a preceding act()"));
        }
        if !reward.is_finite() {
            return Err(PyValueError::new_err(format!(
                "reward {reward} must be finite"
            )));
        }
        let learner = self.learner.get_mut().map_err(|_| poisoned())?;
        learner.reward(reward, &mut self.rng);
        self.pending = false;
        Ok(())
    }

    fn end_episode(&mut self) -> PyResult<()> {
        let learner = self.learner.get_mut().map_err(|_| poisoned())?;
        learner.end_episode(&mut self.rng);
        self.pending = false;
        Ok(())
    }

    /// The learner's value of `action` for `bits`, if any rule covers it.
    fn value(&self, bits: Vec<u8>, action: usize) -> PyResult<Option<f64>> {
        let learner = self.learner.lock().map_err(|_| poisoned())?;
        let input = bools(&bits, learner.input_bits())?;
        Ok(learner.value(&input, action))
    }

    #[getter]
    fn actions(&self) -> PyResult<usize> {
        Ok(self.learner.lock().map_err(|_| poisoned())?.actions())
    }
}
