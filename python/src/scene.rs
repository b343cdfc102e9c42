//! `silrrt.Scene`: a planning problem (robot, bounds, obstacles, start,
//! goal), loaded and validated by the core's scene loader.

use crate::convert;
use crate::errors;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use silrrt_core::generate::Env;
use silrrt_core::scene::Scene;
use std::path::PathBuf;
use std::sync::Arc;

/// A scene: load one with `Scene.load(path)` or `Scene.from_dict(d)`.
#[pyclass(name = "Scene", module = "silrrt", frozen)]
#[derive(Clone)]
pub struct PyScene {
    /// Shared, so that plans on other threads hold it without copying.
    pub inner: Arc<Scene>,
}

impl PyScene {
    /// Wraps a core scene.
    pub fn of(scene: Scene) -> PyScene {
        PyScene {
            inner: Arc::new(scene),
        }
    }
}

#[pymethods]
impl PyScene {
    /// Loads a scene file; errors name the file and the JSON path.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<PyScene> {
        Scene::load(&path).map(PyScene::of).map_err(errors::scene)
    }

    /// A scene from the dict form of a scene file (as `to_dict` returns).
    #[staticmethod]
    #[pyo3(signature = (d, name = "<dict>"))]
    fn from_dict(d: &Bound<'_, PyAny>, name: &str) -> PyResult<PyScene> {
        let text = convert::py_to_json(d)?;
        Scene::from_json(name, &text)
            .map(PyScene::of)
            .map_err(errors::scene)
    }

    /// A scene from the JSON text of a scene file.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_json(text: &str, name: &str) -> PyResult<PyScene> {
        Scene::from_json(name, text)
            .map(PyScene::of)
            .map_err(errors::scene)
    }

    /// The scene file's content as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::json_to_py(py, &self.inner.to_json())
    }

    /// The scene file's content as JSON text.
    fn to_json(&self) -> String {
        self.inner.to_json()
    }

    /// Writes the scene file (to a temporary name, then renamed).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.inner.save(&path).map_err(errors::scene)
    }

    /// Whether `config` is valid: inside the bounds and the joint limits,
    /// touching no obstacle, no self-collision.
    fn check(&self, config: Vec<f64>) -> PyResult<bool> {
        let q = convert::config(&self.inner.robot, "config", &config)?;
        Ok(self.inner.checker().config_valid(&q))
    }

    /// Whether the motion from `a` to `b` is valid: both ends valid and the
    /// motion between them, as the planners check it.
    fn check_motion(&self, a: Vec<f64>, b: Vec<f64>) -> PyResult<bool> {
        let robot = &self.inner.robot;
        let (a, b) = (
            convert::config(robot, "a", &a)?,
            convert::config(robot, "b", &b)?,
        );
        let mut checker = self.inner.checker();
        Ok(checker.config_valid(&a) && checker.config_valid(&b) && checker.motion_valid(&a, &b))
    }

    /// The scene's label.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The robot's environment name: "2d", "rigid", "3d" or "snake".
    #[getter]
    fn env(&self) -> &'static str {
        Env::of_robot(&self.inner.robot).name()
    }

    /// Coordinates per configuration.
    #[getter]
    fn dims(&self) -> usize {
        self.inner.robot.dims()
    }

    /// The start configuration.
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, &self.inner.start)
    }

    /// The goal configuration.
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::array1(py, &self.inner.goal)
    }

    /// The workspace bounds as a `(2, workspace dims)` array: min, then max.
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let b = &self.inner.bounds;
        let mut flat = b.min[..b.dims].to_vec();
        flat.extend_from_slice(&b.max[..b.dims]);
        convert::flat_array2(py, flat, b.dims)
    }

    /// The goal radius, in the metric.
    #[getter]
    fn goal_radius(&self) -> f64 {
        self.inner.goal_radius
    }

    /// The number of obstacles.
    fn __len__(&self) -> usize {
        self.inner.obstacles.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?}, env={:?}, obstacles={})",
            self.inner.name,
            Env::of_robot(&self.inner.robot).name(),
            self.inner.obstacles.len()
        )
    }

    /// Pickles as its JSON text.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let from_json = py.get_type::<PyScene>().getattr("from_json")?;
        (from_json, (self.inner.to_json(), self.inner.name.clone())).into_pyobject(py)
    }
}

/// A scene argument: a `Scene`, or a path to a scene file.
pub fn scene_arg(obj: &Bound<'_, PyAny>) -> PyResult<Arc<Scene>> {
    if let Ok(s) = obj.extract::<PyRef<'_, PyScene>>() {
        return Ok(s.inner.clone());
    }
    let path: PathBuf = obj.extract()?;
    Ok(Scene::load(&path).map_err(errors::scene)?.into())
}
