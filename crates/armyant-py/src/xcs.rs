//! XCS (armyant-xcs) as the engine of `armyant.XCSClassifier`: single-step
//! supervised training on bit rows, predictions from the prediction array,
//! the population in the crate's JSON format and the random stream's exact
//! state, so a pickled estimator continues as the original would.

use armyant_core::Rng;
use armyant_xcs::{Xcs, XcsParams, pack_bits};
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rand::{Rng as _, SeedableRng};

fn xcs_err(e: armyant_xcs::XcsError) -> PyErr {
    PyValueError::new_err(format!("xcs: {e}"))
}

/// One XCS and its random stream.
#[pyclass(module = "armyant._native")]
pub struct XcsCore {
    xcs: Xcs,
    rng: Rng,
    words: Vec<u64>,
}

fn rows<'a>(x: &'a PyReadonlyArray2<'_, u8>, bits: usize) -> PyResult<(&'a [u8], usize)> {
    let shape = x.shape();
    if shape[1] != bits {
        return Err(PyValueError::new_err(format!(
            "X has {} features, but this XCS was built for {bits}",
            shape[1]
        )));
    }
    let s = x
        .as_slice()
        .map_err(|_| PyValueError::new_err("X must be C-contiguous"))?;
    if let Some(v) = s.iter().find(|&&v| v > 1) {
        return Err(PyValueError::new_err(format!(
            "X must hold bits (0 or 1); found {v}"
        )));
    }
    Ok((s, shape[0]))
}

fn pack(row: &[u8], out: &mut [u64]) {
    let bits: Vec<bool> = row.iter().map(|&b| b == 1).collect();
    pack_bits(&bits, out);
}

#[pymethods]
impl XcsCore {
    /// `params_json`: an object of `XcsParams` overrides; `seed`: the
    /// random stream's seed.
    #[new]
    fn new(params_json: &str, input_bits: usize, actions: usize, seed: u64) -> PyResult<Self> {
        let params = crate::params_with_overrides(XcsParams::default(), params_json, "XCS")?;
        let xcs = Xcs::new(params, input_bits, actions).map_err(xcs_err)?;
        let words = vec![0; xcs.words()];
        Ok(XcsCore {
            xcs,
            rng: Rng::seed_from_u64(seed),
            words,
        })
    }

    /// `n` explore problems, each a row of `x` drawn uniformly (with
    /// replacement) from the stream, rewarded `reward` when the action is
    /// `y`'s class index, else 0. The GIL is released.
    fn train(
        &mut self,
        py: Python<'_>,
        x: PyReadonlyArray2<'_, u8>,
        y: PyReadonlyArray1<'_, i64>,
        n: u64,
        reward: f64,
    ) -> PyResult<()> {
        let bits = self.xcs.input_bits();
        let (xs, m) = rows(&x, bits)?;
        let ys = y
            .as_slice()
            .map_err(|_| PyValueError::new_err("y must be C-contiguous"))?;
        if ys.len() != m || m == 0 {
            return Err(PyValueError::new_err(format!(
                "X has {m} rows and y {} labels (need the same, at least 1)",
                ys.len()
            )));
        }
        let actions = self.xcs.actions() as i64;
        if ys.iter().any(|&c| !(0..actions).contains(&c)) {
            return Err(PyValueError::new_err("class index out of range"));
        }
        let (xcs, rng, words) = (&mut self.xcs, &mut self.rng, &mut self.words);
        py.detach(|| -> Result<(), armyant_xcs::XcsError> {
            for _ in 0..n {
                let i = rng.random_range(0..m);
                pack(&xs[i * bits..(i + 1) * bits], words);
                let a = xcs.act_words(words, true, rng)?;
                xcs.reward(if a as i64 == ys[i] { reward } else { 0.0 })?;
                xcs.end_episode(rng)?;
            }
            Ok(())
        })
        .map_err(xcs_err)
    }

    /// One multi-step decision for `bits` (0/1 values): explore picks a
    /// random action of the prediction array and learns, exploit the best
    /// (ties at random) and learns nothing. Follow with [`reward`](Self::reward).
    fn act(&mut self, bits: Vec<u8>, explore: bool) -> PyResult<usize> {
        if bits.len() != self.xcs.input_bits() {
            return Err(PyValueError::new_err(format!(
                "{} observation bits, but this XCS was built for {}",
                bits.len(),
                self.xcs.input_bits()
            )));
        }
        if bits.iter().any(|&b| b > 1) {
            return Err(PyValueError::new_err("observation bits must be 0 or 1"));
        }
        pack(&bits, &mut self.words);
        self.xcs
            .act_words(&self.words, explore, &mut self.rng)
            .map_err(xcs_err)
    }

    /// The reward that followed the last action.
    fn reward(&mut self, reward: f64) -> PyResult<()> {
        self.xcs.reward(reward).map_err(xcs_err)
    }

    /// The episode reached a terminal state: the last action set learns
    /// the last reward with no successor.
    fn end_episode(&mut self) -> PyResult<()> {
        self.xcs.end_episode(&mut self.rng).map_err(xcs_err)
    }

    /// The episode was cut off (truncated): the pending update is dropped.
    fn interrupt_episode(&mut self) {
        self.xcs.interrupt_episode();
    }

    /// The prediction array of every row (`NaN` where no classifier
    /// matches with that action). Changes nothing.
    fn predictions<'py>(
        &mut self,
        py: Python<'py>,
        x: PyReadonlyArray2<'_, u8>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let bits = self.xcs.input_bits();
        let actions = self.xcs.actions();
        let (xs, m) = rows(&x, bits)?;
        let mut out = vec![f64::NAN; m * actions];
        let mut words = vec![0u64; self.xcs.words()];
        for i in 0..m {
            pack(&xs[i * bits..(i + 1) * bits], &mut words);
            for a in 0..actions {
                if let Some(p) = self.xcs.prediction(&words, a) {
                    out[i * actions + a] = p;
                }
            }
        }
        PyArray1::from_vec(py, out).reshape([m, actions])
    }

    /// The population as the crate's JSON (`armyant-xcs population v1`).
    fn to_json(&self) -> String {
        self.xcs.to_json()
    }

    /// Replaces the population with a saved one.
    fn load_json(&mut self, json: &str) -> PyResult<()> {
        self.xcs.load_json(json).map_err(xcs_err)
    }

    /// Macro-classifiers in the population.
    #[getter]
    fn macro_size(&self) -> usize {
        self.xcs.macro_size()
    }

    /// Micro-classifiers (sum of numerosities).
    #[getter]
    fn micro_size(&self) -> u64 {
        self.xcs.micro_size()
    }

    /// The learning clock.
    #[getter]
    fn time(&self) -> u64 {
        self.xcs.time()
    }

    /// The random stream's exact state: `(seed bytes, stream, word position)`.
    fn rng_state(&self) -> (Vec<u8>, u64, u128) {
        (
            self.rng.get_seed().to_vec(),
            self.rng.get_stream(),
            self.rng.get_word_pos(),
        )
    }

    /// Restores a state from [`rng_state`](Self::rng_state).
    fn set_rng_state(&mut self, seed: Vec<u8>, stream: u64, word_pos: u128) -> PyResult<()> {
        let seed: [u8; 32] = seed
            .try_into()
            .map_err(|_| PyValueError::new_err("rng seed must be 32 bytes"))?;
        let mut rng = Rng::from_seed(seed);
        rng.set_stream(stream);
        rng.set_word_pos(word_pos);
        self.rng = rng;
        Ok(())
    }
}
