//! `upright.Model`: an `.osim` model, its structure, inverse dynamics and markers.

use crate::ModelError;
use numpy::{IntoPyArray, PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::collections::HashMap;
use std::path::PathBuf;
use upright_model::dynamics::{inverse_dynamics, kinematics, marker_positions, ForceSet};
use upright_model::{read_file, ReadOptions};

/// An OpenSim model (`.osim`, any version upright reads).
///
/// `coordinates` are the generalised coordinates (coupled ones left out) in model order;
/// `inverse_dynamics` and `marker_positions` take arrays in that order, one state
/// (shape `(n,)`) or a batch (`(k, n)`).
#[pyclass(module = "upright._upright", name = "Model", frozen)]
pub struct Model {
    inner: upright_model::Model,
}

/// Rows of a one- or two-dimensional array with `n` columns.
fn rows(name: &str, a: &PyReadonlyArrayDyn<'_, f64>, n: usize) -> PyResult<(Vec<Vec<f64>>, bool)> {
    let v = a.as_array();
    match v.ndim() {
        1 if v.len() == n => Ok((vec![v.iter().copied().collect()], false)),
        2 if v.shape()[1] == n => Ok((
            v.outer_iter()
                .map(|r| r.iter().copied().collect())
                .collect(),
            true,
        )),
        _ => Err(PyValueError::new_err(format!(
            "{name}: shape {:?}; expected ({n},) or (k, {n}), one value per coordinate in \
             Model.coordinates order",
            v.shape()
        ))),
    }
}

#[pymethods]
impl Model {
    /// Reads the model file at `path`; `skip_unsupported` lists (in `skipped`) instead of
    /// refusing the components upright cannot build.
    #[new]
    #[pyo3(signature = (path, skip_unsupported = false))]
    fn new(path: PathBuf, skip_unsupported: bool) -> PyResult<Self> {
        let inner = read_file(&path, ReadOptions { skip_unsupported })
            .map_err(|e| ModelError::new_err(e.to_string()))?;
        Ok(Self { inner })
    }

    /// Total mass (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    /// Names of the generalised coordinates, in model order.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.inner
            .dof_names()
            .into_iter()
            .map(String::from)
            .collect()
    }

    /// Body names (ground excluded).
    #[getter]
    fn bodies(&self) -> Vec<String> {
        self.inner
            .bodies
            .iter()
            .skip(1)
            .map(|b| b.name.clone())
            .collect()
    }

    /// Range `(min, max)` of every coordinate (rad or m), by name.
    #[getter]
    fn ranges(&self) -> HashMap<String, (f64, f64)> {
        self.inner
            .coordinates
            .iter()
            .map(|c| (c.name.clone(), (c.range[0], c.range[1])))
            .collect()
    }

    /// Default value of every coordinate (rad or m), by name.
    #[getter]
    fn defaults(&self) -> HashMap<String, f64> {
        self.inner
            .coordinates
            .iter()
            .map(|c| (c.name.clone(), c.default_value))
            .collect()
    }

    /// Actuator names.
    #[getter]
    fn actuators(&self) -> Vec<String> {
        self.inner
            .actuators
            .iter()
            .map(|a| a.name.clone())
            .collect()
    }

    /// Markers by name: `(body, (x, y, z))`, the position in the body's frame (m).
    #[getter]
    fn markers(&self) -> HashMap<String, (String, (f64, f64, f64))> {
        self.inner
            .markers
            .iter()
            .map(|m| {
                let p = m.location.to_array();
                (
                    m.name.clone(),
                    (self.inner.bodies[m.body].name.clone(), (p[0], p[1], p[2])),
                )
            })
            .collect()
    }

    /// Components read but not built (with `skip_unsupported`): `(element, name, line)`.
    #[getter]
    fn skipped(&self) -> Vec<(String, String, u32)> {
        self.inner
            .skipped
            .iter()
            .map(|s| (s.element.clone(), s.name.clone(), s.line))
            .collect()
    }

    /// Generalised forces (N·m or N) that give accelerations `udot` at `q`, `u`, with
    /// gravity, passive forces and contact (muscles apply none), as OpenSim's
    /// InverseDynamicsSolver; one state or a batch, in `coordinates` order.
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArrayDyn<'py, f64>,
        u: PyReadonlyArrayDyn<'py, f64>,
        udot: PyReadonlyArrayDyn<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.ndof();
        let (q, batch) = rows("q", &q, n)?;
        let (u, _) = rows("u", &u, n)?;
        let (a, _) = rows("udot", &udot, n)?;
        if q.len() != u.len() || q.len() != a.len() {
            return Err(PyValueError::new_err(format!(
                "q, u and udot hold {}, {} and {} states; give each the same number",
                q.len(),
                u.len(),
                a.len()
            )));
        }
        let m = &self.inner;
        let out: Vec<f64> = py.allow_threads(|| {
            q.iter()
                .zip(&u)
                .zip(&a)
                .flat_map(|((q, u), a)| {
                    inverse_dynamics(m, q, u, a, None, ForceSet::default()).generalized_forces
                })
                .collect()
        });
        let shape = if batch { vec![q.len(), n] } else { vec![n] };
        let arr = numpy::ndarray::ArrayD::from_shape_vec(shape, out)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(arr.into_pyarray(py))
    }

    /// Ground positions (m) of every marker at `q`: shape `(markers, 3)`, or
    /// `(k, markers, 3)` for a batch; marker order as `marker_names`.
    fn marker_positions<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArrayDyn<'py, f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.inner.ndof();
        let (q, batch) = rows("q", &q, n)?;
        let m = &self.inner;
        let zeros = vec![0.0; n];
        let out: Vec<f64> = q
            .iter()
            .flat_map(|q| {
                marker_positions(m, &kinematics(m, q, &zeros, &zeros))
                    .into_iter()
                    .flat_map(|p| p.to_array())
            })
            .collect();
        let k = m.markers.len();
        let shape = if batch {
            vec![q.len(), k, 3]
        } else {
            vec![k, 3]
        };
        let arr = numpy::ndarray::ArrayD::from_shape_vec(shape, out)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(arr.into_pyarray(py))
    }

    /// Marker names in the order of `marker_positions`.
    #[getter]
    fn marker_names(&self) -> Vec<String> {
        self.inner.markers.iter().map(|m| m.name.clone()).collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Model('{}', {} coordinates, {} bodies, {:.3} kg)",
            self.inner.file,
            self.inner.ndof(),
            self.inner.bodies.len() - 1,
            self.inner.total_mass()
        )
    }
}
