//! `silrrt.ProblemSet`, `silrrt.Workspace` and `silrrt.generate`: the
//! seeded problem sets on disk, their scenes, point clouds and
//! demonstrations as numpy arrays.

use crate::args::{env_arg, set_arg};
use crate::convert;
use crate::errors;
use crate::scene::PyScene;
use pyo3::exceptions::PyIndexError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use silrrt_core::demos::{DemoOptions, load_demos, run_demos};
use silrrt_core::generate::set::generate_set;
use silrrt_core::generate::{ProblemSet, Shard};
use std::path::PathBuf;
use std::sync::Arc;

/// A problem set folder (as `silrrt generate` writes it).
///
/// `len(s)` is the number of workspaces present; `s[i]` is the `i`-th of
/// them, a `Workspace`; `s.scene(w, j)` loads one scenario.
#[pyclass(name = "ProblemSet", module = "silrrt", frozen)]
pub struct PyProblemSet {
    inner: Arc<ProblemSet>,
    present: Vec<usize>,
}

impl PyProblemSet {
    /// Opens the set in `path`, listing the workspaces present.
    pub fn open(path: PathBuf) -> PyResult<PyProblemSet> {
        let set = ProblemSet::open(&path).map_err(errors::set)?;
        let present = set.present_workspaces();
        Ok(PyProblemSet {
            inner: Arc::new(set),
            present,
        })
    }
}

#[pymethods]
impl PyProblemSet {
    /// Opens the set in `path` (its `manifest.json` must be there).
    #[new]
    fn new(path: PathBuf) -> PyResult<PyProblemSet> {
        PyProblemSet::open(path)
    }

    /// The folder.
    #[getter]
    fn path(&self) -> String {
        self.inner.dir.display().to_string()
    }

    /// The environment: "2d", "rigid", "3d" or "snake".
    #[getter]
    fn env(&self) -> &'static str {
        self.inner.manifest.env.name()
    }

    /// The set's name, e.g. "test" or "validation-hard".
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.manifest.set.name()
    }

    /// Scenarios per workspace.
    #[getter]
    fn scenarios(&self) -> usize {
        self.inner.manifest.spec.scenarios
    }

    /// The indices of the workspaces present on disk.
    #[getter]
    fn workspaces(&self) -> Vec<usize> {
        self.present.clone()
    }

    fn __len__(&self) -> usize {
        self.present.len()
    }

    /// The `i`-th workspace present (negative indices count from the end).
    fn __getitem__(&self, i: isize) -> PyResult<PyWorkspace> {
        let n = self.present.len() as isize;
        let k = if i < 0 { i + n } else { i };
        if !(0..n).contains(&k) {
            return Err(PyIndexError::new_err(format!(
                "workspace {i} out of range: the set has {n} present"
            )));
        }
        Ok(PyWorkspace {
            set: self.inner.clone(),
            index: self.present[k as usize],
        })
    }

    /// Workspace `index` (its number in the set, as in `ws-0042`).
    fn workspace(&self, index: usize) -> PyResult<PyWorkspace> {
        if !self.present.contains(&index) {
            return Err(errors::SetError::new_err(format!(
                "{}: no workspace {index} on disk",
                self.inner.dir.display()
            )));
        }
        Ok(PyWorkspace {
            set: self.inner.clone(),
            index,
        })
    }

    /// Scenario `j` of workspace `w`.
    fn scene(&self, w: usize, j: usize) -> PyResult<PyScene> {
        self.inner.scene(w, j).map(PyScene::of).map_err(errors::set)
    }

    fn __repr__(&self) -> String {
        format!(
            "ProblemSet({:?}, env={:?}, set={:?}, workspaces={})",
            self.path(),
            self.env(),
            self.name(),
            self.present.len()
        )
    }

    /// Pickles as its folder.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        (py.get_type::<PyProblemSet>(), (self.path(),)).into_pyobject(py)
    }
}

/// One workspace of a set: its scenarios, point cloud and demonstrations.
#[pyclass(name = "Workspace", module = "silrrt", frozen)]
pub struct PyWorkspace {
    set: Arc<ProblemSet>,
    index: usize,
}

#[pymethods]
impl PyWorkspace {
    /// Its number in the set.
    #[getter]
    fn index(&self) -> usize {
        self.index
    }

    fn __len__(&self) -> usize {
        self.set.manifest.spec.scenarios
    }

    /// Scenario `j`.
    fn scene(&self, j: usize) -> PyResult<PyScene> {
        if j >= self.set.manifest.spec.scenarios {
            return Err(PyIndexError::new_err(format!(
                "scenario {j} out of range: workspaces have {}",
                self.set.manifest.spec.scenarios
            )));
        }
        self.set
            .scene(self.index, j)
            .map(PyScene::of)
            .map_err(errors::set)
    }

    fn __getitem__(&self, j: usize) -> PyResult<PyScene> {
        self.scene(j)
    }

    /// Every scenario, in order.
    fn scenes(&self) -> PyResult<Vec<PyScene>> {
        (0..self.set.manifest.spec.scenarios)
            .map(|j| self.scene(j))
            .collect()
    }

    /// The obstacles' point clouds: `(surface, interior)`, each an
    /// `(n, workspace dims)` array.
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let cloud = self.set.points(self.index).map_err(errors::set)?;
        let surface = convert::flat_array2(py, cloud.surface, cloud.dims);
        let interior = convert::flat_array2(py, cloud.interior, cloud.dims);
        (surface, interior).into_pyobject(py)
    }

    /// The demonstrations (`silrrt demos` must have run on the set): a list
    /// of dicts with `scenario`, `start`, `goal`, `path` (an `(n, dims)`
    /// array), `cost`, `seed` and `attempt`.
    fn demos<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let w = load_demos(&self.set, self.index).map_err(errors::set)?;
        let dims = self.set.manifest.env.robot().dims();
        let list = PyList::empty(py);
        for d in &w.demos {
            let item = PyDict::new(py);
            item.set_item("scenario", d.scenario)?;
            item.set_item("attempt", d.attempt)?;
            item.set_item("start", convert::array1(py, &d.start))?;
            item.set_item("goal", convert::array1(py, &d.goal))?;
            item.set_item("path", convert::array2(py, &d.path, dims))?;
            item.set_item("cost", d.cost)?;
            item.set_item("seed", d.seed)?;
            list.append(item)?;
        }
        Ok(list)
    }

    fn __repr__(&self) -> String {
        format!("Workspace({}, scenarios={})", self.index, self.__len__())
    }
}

/// Writes problem set `set` of `env` into `out`, as `silrrt generate`
/// does (same seeds, same files); `workspaces` and `scenarios` shrink it.
/// Returns the set, opened.
#[pyfunction]
#[pyo3(signature = (env, set, out, workspaces = None, scenarios = None))]
pub fn generate(
    py: Python<'_>,
    env: &str,
    set: &str,
    out: PathBuf,
    workspaces: Option<usize>,
    scenarios: Option<usize>,
) -> PyResult<PyProblemSet> {
    let env = env_arg(env)?;
    let kind = set_arg(set)?;
    let mut spec = kind.spec();
    if let Some(w) = workspaces {
        spec.workspaces = w;
    }
    if let Some(s) = scenarios {
        if s > 100 {
            return Err(errors::SetError::new_err(format!(
                "scenarios: at most 100 (scene files are numbered 00-99), got {s}"
            )));
        }
        spec.scenarios = s;
    }
    let dir = out.clone();
    py.detach(move || generate_set(&dir, env, kind, spec, Shard::ALL))
        .map_err(errors::set)?;
    PyProblemSet::open(out)
}

/// Computes the demonstrations of every workspace of the set in `path`
/// that lacks them, as `silrrt demos` does (anytime RRT* with `samples`
/// samples per scenario, in parallel over the cores). Returns how many
/// demonstrations it wrote.
#[pyfunction]
#[pyo3(signature = (path, samples = silrrt_core::demos::DEMO_SAMPLES))]
pub fn demos(py: Python<'_>, path: PathBuf, samples: usize) -> PyResult<usize> {
    let set = ProblemSet::open(&path).map_err(errors::set)?;
    let opts = DemoOptions {
        samples,
        ..DemoOptions::default()
    };
    let summary = py
        .detach(move || run_demos(&set, opts))
        .map_err(errors::set)?;
    Ok(summary.demos)
}
