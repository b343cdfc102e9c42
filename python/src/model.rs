//! `silrrt.Model`: a shipped or trained model folder, loaded once, for
//! planning (`silrrt.plan(..., model=m)`) and for studying the learned
//! sampler's distribution (`Model.mixture`).

use crate::args::{backend_arg, env_arg, planner_arg};
use crate::convert;
use crate::errors;
use crate::scene::scene_arg;
use burn::tensor::Device;
use numpy::IntoPyArray;
use numpy::ndarray::Array1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use silrrt_core::generate::Env;
use silrrt_learn::model::inference_cache::InferenceCache;
use silrrt_learn::model::learned_sampler::LearnedSampler;
use silrrt_learn::model::mpnet::Mpnet;
use silrrt_learn::model::{BackendKind, Models};
use silrrt_learn::registry::{self, Learned, ModelRole, PlannerKind, ResolvedPlan, model_folder};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

/// Where the shipped models are: `$SILRRT_MODELS`, else the repository's
/// `assets/models` that this package was built from.
pub fn default_models_dir() -> PathBuf {
    std::env::var_os("SILRRT_MODELS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            // The repository root is this crate's parent folder.
            let root = Path::new(env!("CARGO_MANIFEST_DIR"));
            root.parent()
                .unwrap_or(root)
                .join(silrrt_learn::registry::MODELS_DIR)
        })
}

/// The shipped folder of `env`'s model for `role`, under [`default_models_dir`].
pub fn shipped_model_dir(env: Env, role: ModelRole) -> PathBuf {
    default_models_dir().join(model_folder(env, role))
}

/// A loaded model folder: a sampler (with its estimator) or an MPNet, on a
/// device, with the cache of scene encodings that plans on it share.
pub struct LoadedModel {
    /// The folder.
    pub dir: PathBuf,
    /// The backend asked for.
    pub backend: BackendKind,
    /// The device it runs on.
    pub device: Device,
    /// A sampler model, or
    pub sampler: Option<Models>,
    /// an MPNet model.
    pub mpnet: Option<Mpnet>,
    /// Plans on the same obstacles encode them once.
    pub cache: InferenceCache,
}

impl LoadedModel {
    /// Loads `dir` as a model of `role`.
    pub fn load(dir: &Path, role: ModelRole, backend: BackendKind) -> PyResult<LoadedModel> {
        let device = backend.device();
        let (sampler, mpnet) = if role == ModelRole::Mpnet {
            (
                None,
                Some(Mpnet::load(dir, &device).map_err(errors::model)?),
            )
        } else {
            (
                Some(Models::load(dir, &device).map_err(errors::model)?),
                None,
            )
        };
        let loaded = LoadedModel {
            dir: dir.to_path_buf(),
            backend,
            device,
            sampler,
            mpnet,
            cache: InferenceCache::default(),
        };
        if let Some(m) = &loaded.sampler {
            registry::warm_up_sampler(m, &loaded.device, Some(&loaded.cache));
        }
        Ok(loaded)
    }

    /// Loads `dir` once per process and backend; later calls share it.
    pub fn shared(dir: &Path, role: ModelRole, backend: BackendKind) -> PyResult<Arc<LoadedModel>> {
        type Key = (PathBuf, bool, &'static str);
        static LOADED: OnceLock<Mutex<HashMap<Key, Arc<LoadedModel>>>> = OnceLock::new();
        let key = (dir.to_path_buf(), role == ModelRole::Mpnet, backend.name());
        let map = LOADED.get_or_init(Default::default);
        if let Some(m) = map.lock().expect("model map").get(&key) {
            return Ok(m.clone());
        }
        let m = Arc::new(LoadedModel::load(dir, role, backend)?);
        map.lock().expect("model map").insert(key, m.clone());
        Ok(m)
    }

    /// The environment the model was trained for.
    pub fn env(&self) -> Option<Env> {
        match (&self.sampler, &self.mpnet) {
            (Some(m), _) => Some(m.meta.env),
            (None, Some(m)) => Some(m.meta.env),
            (None, None) => None,
        }
    }

    /// The models as the planner registry takes them (this folder stands
    /// for every learned planner of its kind).
    pub fn learned(&self, plan: &ResolvedPlan) -> Learned<'_> {
        let mut learned = Learned::for_plan(&self.device, plan);
        learned.inference_cache = Some(&self.cache);
        learned.mpnet = self.mpnet.as_ref();
        match &self.sampler {
            Some(m) => learned.with_every_sampler(m),
            None => learned,
        }
    }
}

/// A model folder loaded for planning and for the sampler's distribution.
///
/// `Model(path=None, env=None, planner="sil-rrt-star", backend="cpu")`:
/// without `path`, the shipped folder of `env` for that planner.
#[pyclass(name = "Model", module = "silrrt", frozen)]
pub struct PyModel {
    /// The loaded folder, shared with the plans that use it.
    pub inner: Arc<LoadedModel>,
    role: ModelRole,
}

#[pymethods]
impl PyModel {
    #[new]
    #[pyo3(signature = (path = None, env = None, planner = "sil-rrt-star", backend = "cpu"))]
    fn new(
        path: Option<PathBuf>,
        env: Option<&str>,
        planner: &str,
        backend: &str,
    ) -> PyResult<PyModel> {
        let kind = planner_arg(planner)?;
        let role = kind.model().ok_or_else(|| {
            errors::PlanError::new_err(format!("planner {planner:?} uses no model"))
        })?;
        let dir = match (path, env) {
            (Some(p), _) => p,
            (None, Some(e)) => shipped_model_dir(env_arg(e)?, role),
            (None, None) => {
                return Err(errors::ModelError::new_err(
                    "Model: give a folder (path=...) or an environment (env=...)",
                ));
            }
        };
        Ok(PyModel {
            inner: Arc::new(LoadedModel::load(&dir, role, backend_arg(backend)?)?),
            role,
        })
    }

    /// The folder it was loaded from.
    #[getter]
    fn path(&self) -> String {
        self.inner.dir.display().to_string()
    }

    /// The environment it was trained for.
    #[getter]
    fn env(&self) -> &'static str {
        self.inner.env().map_or("", |e| e.name())
    }

    /// Mixture components of the sampler's head (1 for the paper's single
    /// Gaussian); 0 for an MPNet model.
    #[getter]
    fn components(&self) -> usize {
        self.inner
            .sampler
            .as_ref()
            .map_or(0, |m| m.sampler.components())
    }

    /// How many branch nodes the decoder reads.
    #[getter]
    fn context_nodes(&self) -> usize {
        self.inner
            .sampler
            .as_ref()
            .map_or(0, |m| m.meta.sampler.context_nodes)
    }

    /// The Gaussians a learned draw samples from when a tree extends the
    /// last node of `branch` (an `(n, dims)` array, oldest first) towards
    /// `target`: a dict of `weights` `(K,)`, `means` `(K, dims)` and `stds`
    /// `(K, dims)`, in configuration space. Empty arrays when every draw
    /// would be uniform (no obstacles, or an empty branch).
    fn mixture<'py>(
        &self,
        py: Python<'py>,
        scene: &Bound<'py, PyAny>,
        target: Vec<f64>,
        branch: Vec<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let scene = scene_arg(scene)?;
        let Some(models) = &self.inner.sampler else {
            return Err(errors::ModelError::new_err(format!(
                "{}: an MPNet model has no sampler mixture",
                self.inner.dir.display()
            )));
        };
        if models.meta.env != Env::of_robot(&scene.robot) {
            return Err(errors::ModelError::new_err(format!(
                "{}: a model for {} cannot sample for a {} scene",
                self.inner.dir.display(),
                models.meta.env.name(),
                Env::of_robot(&scene.robot).name()
            )));
        }
        let target = convert::config(&scene.robot, "target", &target)?;
        let branch = convert::path(&scene.robot, "branch", &branch)?;
        let dims = scene.robot.dims();
        let inner = self.inner.clone();
        let context_nodes = models.meta.sampler.context_nodes;
        let components = py.detach(move || {
            let net = &inner.sampler.as_ref().expect("checked above").sampler;
            LearnedSampler::new(net, context_nodes, inner.device.clone(), 0.0)
                .with_inference_cache(&inner.cache, 0)
                .mixture(&scene, &target, &branch)
        });
        let weights: Vec<f64> = components.iter().map(|c| c.weight).collect();
        let means: Vec<_> = components.iter().map(|c| c.gaussian.mean).collect();
        let stds: Vec<_> = components.iter().map(|c| c.gaussian.std).collect();
        let d = PyDict::new(py);
        d.set_item("weights", Array1::from(weights).into_pyarray(py))?;
        d.set_item("means", convert::array2(py, &means, dims))?;
        d.set_item("stds", convert::array2(py, &stds, dims))?;
        Ok(d)
    }

    /// The model as a callable: `model(scene, target, branch)` is
    /// [`mixture`](Self::mixture).
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        scene: &Bound<'py, PyAny>,
        target: Vec<f64>,
        branch: Vec<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.mixture(py, scene, target, branch)
    }

    fn __repr__(&self) -> String {
        format!("Model({:?}, env={:?})", self.path(), self.env())
    }

    /// Pickles as its folder, role and backend (the weights are read again).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let planner = match self.role {
            ModelRole::Pretrained => PlannerKind::SilRrtStar,
            ModelRole::Paper => PlannerKind::SilRrtStarPaper,
            ModelRole::Wsil => PlannerKind::SilRrtStarWsil,
            ModelRole::Mpnet => PlannerKind::MpnetNr,
        };
        let cls = py.get_type::<PyModel>();
        let args = (
            self.path(),
            py.None(),
            planner.name(),
            self.inner.backend.name(),
        );
        (cls, args).into_pyobject(py)
    }
}
