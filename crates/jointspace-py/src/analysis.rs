//! Design analysis for Python (Craig §8.5, course §10): the reachable and dexterous workspaces,
//! dexterity maps, the length sum and structural length index, isotropic and singular
//! configurations, task requirements.

use std::sync::Arc;

use jointspace::analysis::{
    self, DexterityMap, IsotropyOptions, MapQuantity, MapRows, SingularityOptions, Statistic, TaskAxes,
    Workspace, WorkspaceOptions,
};
use jointspace::ik::{IkOptions, IkSolver, IkWorkspace};
use jointspace::{Error, Model};
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;

use crate::batched::map_rows;
use crate::convert::IntoPy;
use crate::drives::PySensor;
use crate::model::PyModel;

/// (k, 3) array of points.
fn points<'py>(
    py: Python<'py>,
    p: &[jointspace::nalgebra::Vector3<f64>],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = p.iter().flat_map(|v| [v.x, v.y, v.z]).collect();
    PyArray1::from_vec(py, flat).reshape([p.len(), 3])
}

/// An image (height, width) and its extent (u_min, u_max, v_min, v_max).
type Image<'py> = (Bound<'py, PyArray2<f64>>, (f64, f64, f64, f64));

fn image<'py, T: Copy + Into<f64>>(py: Python<'py>, s: &analysis::Slice<T>) -> PyResult<Image<'py>> {
    let values: Vec<f64> = s.values.iter().map(|&v| v.into()).collect();
    let [a, b, c, d] = s.extent;
    Ok((
        PyArray1::from_vec(py, values).reshape([s.height, s.width])?,
        (a, b, c, d),
    ))
}

fn axis(name: &str) -> PyResult<usize> {
    match name {
        "x" => Ok(0),
        "y" => Ok(1),
        "z" => Ok(2),
        other => Err(Error::unknown_name("axis", other, ["x", "y", "z"])).py(),
    }
}

fn quantity(name: &str) -> PyResult<MapQuantity> {
    match name {
        "manipulability" => Ok(MapQuantity::Manipulability),
        "inverse_condition" => Ok(MapQuantity::InverseCondition),
        "sigma_min" => Ok(MapQuantity::SigmaMin),
        other => Err(Error::unknown_name(
            "quantity",
            other,
            ["manipulability", "inverse_condition", "sigma_min"],
        ))
        .py(),
    }
}

fn statistic(name: &str) -> PyResult<Statistic> {
    match name {
        "mean" => Ok(Statistic::Mean),
        "max" => Ok(Statistic::Max),
        other => Err(Error::unknown_name("statistic", other, ["mean", "max"])).py(),
    }
}

/// The reachable workspace WS₁ of a robot, sampled in joint space and binned into voxels (cells
/// in the plane for a planar arm); made by `Robot.workspace`.
#[pyclass(frozen, name = "Workspace", module = "jointspace._core")]
pub struct PyWorkspace {
    model: Arc<Model>,
    solver: Arc<IkSolver>,
    inner: Workspace,
}

#[pymethods]
impl PyWorkspace {
    /// The reachable volume, m³ (m² for a planar arm): occupied voxels × voxel volume.
    #[getter]
    fn reachable_volume(&self) -> f64 {
        self.inner.reachable_volume()
    }

    /// Its standard error from the sampling (Poisson bootstrap of the voxel occupancy; the
    /// discretisation of the boundary is not included), m³ or m².
    #[getter]
    fn volume_error(&self) -> f64 {
        self.inner.volume_standard_error()
    }

    /// Joint-space samples drawn.
    #[getter]
    fn samples(&self) -> usize {
        self.inner.samples()
    }

    /// Voxel edge, m.
    #[getter]
    fn voxel(&self) -> f64 {
        self.inner.grid().voxel()
    }

    /// Whether the arm moves in a plane (then volumes are areas).
    #[getter]
    fn planar(&self) -> bool {
        self.inner.grid().is_planar()
    }

    /// (samples (k,), volume (k,)): the volume as the sample count grows, from the same run.
    fn convergence<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (n, v): (Vec<f64>, Vec<f64>) = self
            .inner
            .convergence()
            .into_iter()
            .map(|(n, v)| (n as f64, v))
            .unzip();
        (PyArray1::from_vec(py, n), PyArray1::from_vec(py, v))
    }

    /// The hit counts of the voxel layer across `axis` ("x", "y", "z"; "z" for a planar arm)
    /// at `value` (m): (image (height, width), extent (u_min, u_max, v_min, v_max)).
    #[pyo3(signature = (axis = "z", value = 0.0))]
    fn slice<'py>(&self, py: Python<'py>, axis: &str, value: f64) -> PyResult<Image<'py>> {
        image(py, &self.inner.slice(self::axis(axis)?, value).py()?)
    }

    /// Centres of the occupied voxels with an empty face neighbour, (k, 3), m.
    #[getter]
    fn boundary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        points(py, &self.inner.boundary())
    }

    /// Centres of the occupied voxels, (k, 3), m.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        points(py, &self.inner.occupied())
    }

    /// WS₂: at each occupied voxel centre (as in `points`), the fraction of `orientations`
    /// tool orientations that inverse kinematics reaches, joint limits kept: spread uniformly
    /// over all rotations (seeded), or for a planar arm its tool orientation at q = 0 turned
    /// about the plane's normal in equal steps.
    #[pyo3(signature = (orientations = 64, seed = 0))]
    fn dexterous<'py>(
        &self,
        py: Python<'py>,
        orientations: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let centres: Vec<[f64; 3]> = self.inner.occupied().iter().map(|p| [p.x, p.y, p.z]).collect();
        let (model, solver, grid) = (&self.model, &self.solver, self.inner.grid());
        let fractions = py
            .detach(|| {
                let rotations = if grid.is_planar() {
                    let mut data = jointspace::Data::new(model);
                    jointspace::kinematics::forward_kinematics(model, &mut data, &vec![0.0; model.dof()])?;
                    let normal = grid.axes().column(2).into_owned();
                    analysis::in_plane_rotations(&data.tool_pose.rotation, &normal, orientations)?
                } else {
                    analysis::uniform_rotations(orientations, seed)?
                };
                analysis::orientation_fractions(model, solver, &centres, &rotations, &IkOptions::default())
            })
            .py()?;
        Ok(PyArray1::from_vec(py, fractions))
    }

    /// The dexterous volume: the voxels whose orientation `fractions` (from `dexterous`) reach
    /// `fraction` (default 1: every orientation), m³ or m².
    #[pyo3(signature = (fractions, fraction = 1.0))]
    fn dexterous_volume(&self, fractions: Vec<f64>, fraction: f64) -> PyResult<f64> {
        analysis::dexterous_volume(&fractions, fraction, self.inner.grid().cell_measure()).py()
    }

    /// w, κ and σ_min at every sample, per voxel: the position rows, or with `length` (m) all
    /// rows with the linear ones divided by it.
    #[pyo3(signature = (length = None))]
    fn dexterity_map(&self, py: Python<'_>, length: Option<f64>) -> PyResult<PyDexterityMap> {
        let rows = length.map_or(MapRows::Position, |length| MapRows::Full { length });
        let inner = py
            .detach(|| analysis::dexterity_map(&self.model, &self.inner, rows))
            .py()?;
        Ok(PyDexterityMap { inner })
    }
}

/// Dexterity per voxel of a workspace: manipulability, inverse condition 1/κ and σ_min.
#[pyclass(frozen, name = "DexterityMap", module = "jointspace._core")]
pub struct PyDexterityMap {
    inner: DexterityMap,
}

#[pymethods]
impl PyDexterityMap {
    /// A layer of `quantity` ("manipulability", "inverse_condition", "sigma_min") by
    /// `statistic` ("mean", "max"): (image, extent), NaN where no sample fell.
    #[pyo3(signature = (axis = "z", value = 0.0, quantity = "manipulability", statistic = "mean"))]
    fn slice<'py>(
        &self,
        py: Python<'py>,
        axis: &str,
        value: f64,
        quantity: &str,
        statistic: &str,
    ) -> PyResult<Image<'py>> {
        let s = self
            .inner
            .slice(
                self::axis(axis)?,
                value,
                self::quantity(quantity)?,
                self::statistic(statistic)?,
            )
            .py()?;
        image(py, &s)
    }

    /// The per-voxel values at the occupied voxels, in the order of `Workspace.points`.
    #[pyo3(signature = (quantity = "manipulability", statistic = "mean"))]
    fn values<'py>(
        &self,
        py: Python<'py>,
        quantity: &str,
        statistic: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let all = self
            .inner
            .values(self::quantity(quantity)?, self::statistic(statistic)?);
        let occupied = self
            .inner
            .counts()
            .iter()
            .zip(all)
            .filter(|(c, _)| **c > 0)
            .map(|(_, v)| v);
        Ok(PyArray1::from_vec(py, occupied.collect()))
    }

    /// The volume average of `quantity` over the workspace (voxels weighted by volume).
    #[pyo3(signature = (quantity = "manipulability", statistic = "mean"))]
    fn average(&self, quantity: &str, statistic: &str) -> PyResult<f64> {
        Ok(self
            .inner
            .volume_average(self::quantity(quantity)?, self::statistic(statistic)?))
    }

    /// Gosselin and Angeles' global conditioning index ∫ 1/κ dW / ∫ dW, in [0, 1].
    #[getter]
    fn gci(&self) -> f64 {
        self.inner.global_conditioning_index()
    }

    /// The fraction of the workspace volume whose 1/κ (by `statistic`) is at least `threshold`.
    #[pyo3(signature = (threshold, statistic = "mean"))]
    fn well_conditioned_fraction(&self, threshold: f64, statistic: &str) -> PyResult<f64> {
        self.inner
            .well_conditioned_fraction(threshold, self::statistic(statistic)?)
            .py()
    }
}

/// The length sum of a robot (Craig §8.5): L over its modified DH table, m.
#[pyclass(frozen, name = "LengthSum", module = "jointspace._core")]
pub struct PyLengthSum {
    /// Term i: |a_{i−1}| + |d_i| (a prismatic joint: its travel), m, one per joint.
    #[pyo3(get)]
    terms: Vec<f64>,
    /// Craig's L = Σ terms, m.
    #[pyo3(get)]
    table: f64,
    /// The tool point's distance from the last frame {n}, m.
    #[pyo3(get)]
    tool: f64,
    /// table + tool, m.
    #[pyo3(get)]
    total: f64,
}

#[pymethods]
impl PyLengthSum {
    fn __repr__(&self) -> String {
        format!(
            "LengthSum(table={:.6}, tool={:.6}, total={:.6})",
            self.table, self.tool, self.total
        )
    }
}

#[pymethods]
impl PyModel {
    /// The reachable workspace from `samples` uniform joint samples (seeded by `seed`) binned
    /// into voxels of edge `voxel` m (default: sized from the arm), in Rust threads.
    #[pyo3(signature = (samples = 1_000_000, voxel = None, seed = 0))]
    fn workspace(
        &self,
        py: Python<'_>,
        samples: usize,
        voxel: Option<f64>,
        seed: u64,
    ) -> PyResult<PyWorkspace> {
        let options = WorkspaceOptions {
            samples,
            seed,
            voxel,
            grid: None,
        };
        let inner = py
            .detach(|| analysis::reachable_workspace(&self.model, &options))
            .py()?;
        Ok(PyWorkspace {
            model: Arc::clone(&self.model),
            solver: Arc::clone(&self.ik),
            inner,
        })
    }

    /// The course's length sum L = Σ (a_{i−1} + d_i) over the modified DH table.
    fn length_sum(&self) -> PyResult<PyLengthSum> {
        let l = analysis::length_sum(&self.model).py()?;
        Ok(PyLengthSum {
            terms: l.terms,
            table: l.table,
            tool: l.tool,
            total: l.total,
        })
    }

    /// Q_L = L / ∛W (planar: L / √A), with L the length sum to the tool point (`total`, which
    /// counts the last link a planar arm keeps in its tool frame) and W the `workspace`'s volume.
    fn structural_length_index(&self, workspace: PyRef<'_, PyWorkspace>) -> PyResult<f64> {
        let l = analysis::length_sum(&self.model).py()?.total;
        let w = workspace.inner.reachable_volume();
        if workspace.inner.grid().is_planar() {
            analysis::structural_length_index_planar(l, w).py()
        } else {
            analysis::structural_length_index(l, w).py()
        }
    }

    /// The most isotropic configuration found (largest 1/κ of the `axes` rows, the linear rows
    /// divided by `length` m), by Nelder–Mead from `starts` seeded starts: (q, 1/κ).
    #[pyo3(signature = (axes = "translation", length = 1.0, starts = 8, seed = 0))]
    fn isotropic_configuration<'py>(
        &self,
        py: Python<'py>,
        axes: &str,
        length: f64,
        starts: usize,
        seed: u64,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64)> {
        let options = IsotropyOptions {
            axes: TaskAxes::parse(axes).py()?,
            length,
            starts,
            seed,
            ..IsotropyOptions::default()
        };
        let best = py
            .detach(|| analysis::isotropic_configuration(&self.model, &options))
            .py()?;
        Ok((PyArray1::from_vec(py, best.q), best.inverse_condition))
    }

    /// Whether the singularity at `q` lies on the workspace boundary or inside it (Craig §5.8):
    /// (kind "regular" | "boundary" | "interior", lost direction [v; ω] (6,), +ε reachable,
    /// −ε reachable).
    #[pyo3(signature = (q, axes = "all"))]
    fn classify_singularity<'py>(
        &self,
        py: Python<'py>,
        q: Vec<f64>,
        axes: &str,
    ) -> PyResult<(&'static str, Bound<'py, PyArray1<f64>>, bool, bool)> {
        let options = SingularityOptions {
            axes: TaskAxes::parse(axes).py()?,
            ..SingularityOptions::default()
        };
        let mut work = IkWorkspace::new(&self.model);
        let c = analysis::classify_singularity(&self.model, &self.ik, &mut work, &q, &options).py()?;
        Ok((
            c.kind.as_str(),
            PyArray1::from_slice(py, &c.direction),
            c.plus,
            c.minus,
        ))
    }

    /// The largest point mass (kg) at the tool the effort limits hold after gravity, at q
    /// (..., n) → (...,); infinite where no limit binds, 0 where the arm cannot hold itself.
    fn payload_capacity<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        map_rows(slf, &[(q, "q", n)], &[], |m, w, q, out| {
            out[0] = analysis::payload_capacity(m, &mut w.requirements, q[0], None)?.mass;
            Ok(())
        })
    }

    /// The largest tool speed (m/s) along the world `direction` (3,) the velocity limits allow
    /// at q (..., n) → (...,); 0 where the direction is lost at a singularity.
    fn max_tool_speed<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        direction: [f64; 3],
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        map_rows(slf, &[(q, "q", n)], &[], |m, w, q, out| {
            out[0] = analysis::max_tool_speed(m, &mut w.requirements, q[0], direction)?.speed;
            Ok(())
        })
    }

    /// The tool's worst-case resolution per row [x y z rx ry rz] (m, rad) at q (n,) from one
    /// position sensor per joint (encoders, potentiometers): (per row (6,), position norm m,
    /// orientation norm rad).
    fn positioning_resolution<'py>(
        &mut self,
        py: Python<'py>,
        q: Vec<f64>,
        sensors: Vec<PyRef<'py, PySensor>>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64, f64)> {
        let sensors: Vec<_> = sensors.iter().map(|s| s.sensor).collect();
        let r =
            analysis::positioning_resolution(&self.model, &mut self.work.requirements, &q, &sensors).py()?;
        Ok((PyArray1::from_slice(py, &r.axes), r.position, r.orientation))
    }

    /// The task's DOF against the robot's over `samples` seeded configurations: (task dof m,
    /// redundancy n − m, samples where the task rows had rank m, the smallest rank met).
    #[pyo3(signature = (axes, samples = 1000, seed = 0))]
    fn task_fit(
        &self,
        py: Python<'_>,
        axes: &str,
        samples: usize,
        seed: u64,
    ) -> PyResult<(usize, i64, usize, usize)> {
        let axes = TaskAxes::parse(axes).py()?;
        let fit = py
            .detach(|| analysis::task_fit(&self.model, axes, samples, seed, 1e-9))
            .py()?;
        Ok((fit.task_dof, fit.redundancy, fit.full_rank, fit.min_rank))
    }
}

/// Registers the analysis classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWorkspace>()?;
    m.add_class::<PyDexterityMap>()?;
    m.add_class::<PyLengthSum>()?;
    Ok(())
}
