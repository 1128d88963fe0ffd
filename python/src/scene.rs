//! Scenes built in Python — `Scene([Box(size, position, rpy), Sphere(radius, position)])`
//! — or read from a scene TOML file; every argument that takes a scene takes a
//! [`PyScene`], a list of obstacles, a path, or `None` (an empty room).

use std::path::PathBuf;
use std::sync::Arc;

use clamp::api::nalgebra::{DMatrix, Vector3};
use clamp::api::{io, InputKind, Obstacle, Scene, Shape, SignedDistance};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

use crate::arrays::{self, vector};
use crate::errors::{input, IntoPy};

fn three(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<Vector3<f64>> {
    let v = vector(obj, arg)?;
    if v.len() != 3 {
        return Err(input(
            arg,
            InputKind::DimensionMismatch,
            format!("{} values, expected three (x, y, z)", v.len()),
        ));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

fn place(
    shape: Shape,
    position: &Bound<'_, PyAny>,
    rpy: Option<&Bound<'_, PyAny>>,
    name: Option<String>,
) -> PyResult<Obstacle> {
    let rpy = match rpy {
        Some(r) if !r.is_none() => three(r, "rpy")?,
        _ => Vector3::zeros(),
    };
    Obstacle::new(name, shape, three(position, "position")?, rpy).py()
}

/// An obstacle placed in the world, of any shape (the common base of `Box`, `Sphere`,
/// `Cylinder` and `Capsule`).
#[pyclass(name = "Obstacle", module = "clamp", subclass, frozen)]
pub struct PyObstacle {
    /// The obstacle.
    pub obstacle: Obstacle,
}

#[pymethods]
impl PyObstacle {
    /// The shape's name: `box`, `sphere`, `cylinder` or `capsule`.
    #[getter]
    fn shape(&self) -> &'static str {
        self.obstacle.shape().name()
    }
    /// The position of its centre (m).
    #[getter]
    fn position(&self) -> [f64; 3] {
        let p = self.obstacle.position();
        [p.x, p.y, p.z]
    }
    /// Roll, pitch, yaw (rad; URDF convention).
    #[getter]
    fn rpy(&self) -> [f64; 3] {
        let r = self.obstacle.rpy();
        [r.x, r.y, r.z]
    }
    /// Its name, if it was given one.
    #[getter]
    fn name(&self) -> Option<String> {
        self.obstacle.name().map(str::to_string)
    }
    fn __repr__(&self) -> String {
        let p = self.position();
        format!("<{} at {:?}>", self.obstacle.label(), p)
    }
}

/// A box with full edge lengths `size = (x, y, z)` (m) centred at `position`, turned by
/// `rpy` (rad).
#[pyclass(name = "Box", module = "clamp", extends = PyObstacle, frozen)]
pub struct PyBox;

#[pymethods]
impl PyBox {
    #[new]
    #[pyo3(signature = (size, position, rpy=None, name=None))]
    fn new(
        size: &Bound<'_, PyAny>,
        position: &Bound<'_, PyAny>,
        rpy: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let s = three(size, "size")?;
        let obstacle = place(
            Shape::Box {
                size: [s.x, s.y, s.z],
            },
            position,
            rpy,
            name,
        )?;
        Ok(PyClassInitializer::from(PyObstacle { obstacle }).add_subclass(PyBox))
    }
}

/// A ball of `radius` (m) centred at `position`.
#[pyclass(name = "Sphere", module = "clamp", extends = PyObstacle, frozen)]
pub struct PySphere;

#[pymethods]
impl PySphere {
    #[new]
    #[pyo3(signature = (radius, position, name=None))]
    fn new(
        radius: f64,
        position: &Bound<'_, PyAny>,
        name: Option<String>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let obstacle = place(Shape::Sphere { radius }, position, None, name)?;
        Ok(PyClassInitializer::from(PyObstacle { obstacle }).add_subclass(PySphere))
    }
}

/// A cylinder of `radius` and full `length` along its local z axis (m).
#[pyclass(name = "Cylinder", module = "clamp", extends = PyObstacle, frozen)]
pub struct PyCylinder;

#[pymethods]
impl PyCylinder {
    #[new]
    #[pyo3(signature = (radius, length, position, rpy=None, name=None))]
    fn new(
        radius: f64,
        length: f64,
        position: &Bound<'_, PyAny>,
        rpy: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let obstacle = place(Shape::Cylinder { radius, length }, position, rpy, name)?;
        Ok(PyClassInitializer::from(PyObstacle { obstacle }).add_subclass(PyCylinder))
    }
}

/// A capsule: the segment of `length` along its local z axis swept by a ball of `radius` (m).
#[pyclass(name = "Capsule", module = "clamp", extends = PyObstacle, frozen)]
pub struct PyCapsule;

#[pymethods]
impl PyCapsule {
    #[new]
    #[pyo3(signature = (radius, length, position, rpy=None, name=None))]
    fn new(
        radius: f64,
        length: f64,
        position: &Bound<'_, PyAny>,
        rpy: Option<&Bound<'_, PyAny>>,
        name: Option<String>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let obstacle = place(Shape::Capsule { radius, length }, position, rpy, name)?;
        Ok(PyClassInitializer::from(PyObstacle { obstacle }).add_subclass(PyCapsule))
    }
}

/// A room: a list of obstacles (`Scene()` is an empty room).
#[pyclass(name = "Scene", module = "clamp", frozen)]
pub struct PyScene {
    /// The scene.
    pub scene: Arc<Scene>,
}

#[pymethods]
impl PyScene {
    #[new]
    #[pyo3(signature = (obstacles=None))]
    fn new(obstacles: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let mut scene = Scene::empty();
        if let Some(list) = obstacles {
            for item in list.try_iter()? {
                let item = item?;
                let o = item.cast::<PyObstacle>().map_err(|_| {
                    input(
                        "obstacles",
                        InputKind::WrongType,
                        "expected Box, Sphere, Cylinder or Capsule obstacles",
                    )
                })?;
                scene.push(o.get().obstacle.clone());
            }
        }
        Ok(PyScene {
            scene: Arc::new(scene),
        })
    }

    /// Read a scene TOML file (`[[obstacle]]` tables).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Ok(PyScene {
            scene: Arc::new(io::read_scene(&path).py()?),
        })
    }

    /// Parse scene TOML text; `origin` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, origin="scene"))]
    fn from_toml(text: &str, origin: &str) -> PyResult<Self> {
        Ok(PyScene {
            scene: Arc::new(io::parse_scene(text, origin).py()?),
        })
    }

    /// The scene as TOML text, as a scene file holds it.
    fn to_toml(&self) -> String {
        io::format_scene(&self.scene)
    }

    /// Write the scene as a TOML file (whole or not at all).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        io::write_scene(&path, &self.scene).py()
    }

    /// The obstacles.
    #[getter]
    fn obstacles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let items = self
            .scene
            .obstacles()
            .iter()
            .map(|o| {
                Bound::new(
                    py,
                    PyObstacle {
                        obstacle: o.clone(),
                    },
                )
            })
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, items)
    }

    /// Signed distance (m, negative inside) of each point of a `(k, 3)` array to the
    /// nearest obstacle (1e6 in an empty room).
    fn distance<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let p: DMatrix<f64> = arrays::columns(points, "points")?;
        if p.nrows() != 3 {
            return Err(input(
                "points",
                InputKind::DimensionMismatch,
                format!("{} columns, expected 3 (x, y, z)", p.nrows()),
            ));
        }
        let d: Vec<f64> = p
            .column_iter()
            .map(|c| self.scene.distance(&Vector3::new(c[0], c[1], c[2])))
            .collect();
        arrays::to_numpy(py, &[d.len()], &d)
    }

    fn __len__(&self) -> usize {
        self.scene.len()
    }

    fn __repr__(&self) -> String {
        format!("<Scene of {} obstacles>", self.scene.len())
    }
}

/// The scene an argument gives: a [`PyScene`], a list of obstacles, a path to a TOML
/// file, or `None` (an empty room).
pub fn scene_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Arc<Scene>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Arc::new(Scene::empty()));
    };
    if let Ok(s) = obj.cast::<PyScene>() {
        return Ok(s.get().scene.clone());
    }
    if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() {
        return Ok(PyScene::new(Some(obj))?.scene);
    }
    if let Ok(path) = obj.extract::<PathBuf>() {
        return Ok(Arc::new(io::read_scene(&path).py()?));
    }
    Err(input(
        "scene",
        InputKind::WrongType,
        "expected a Scene, a list of obstacles, a path to a scene TOML file, or None",
    ))
}
