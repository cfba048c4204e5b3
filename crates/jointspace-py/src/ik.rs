//! Inverse kinematics for Python: one pose or a batch `(..., 4, 4)`, every closed-form
//! solution, and paths. Results come back packed in one float array per call (rows
//! `[q (n), success, iterations, restarts, position_error, orientation_error, reason, singular]`),
//! which `jointspace.robot` unpacks into `IKSolution` records.

use jointspace::ik::{self, IkMethod, IkOptions, IkReport, Reason};
use jointspace::spatial::Pose;
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;

use crate::batched::map_rows;
use crate::convert::{f64_array, new_array, read_pose, slice_mut, IntoPy};
use crate::model::PyModel;

/// Values after q in a packed result row.
const REPORT_LEN: usize = 7;

fn write_report(r: &IkReport, out: &mut [f64]) {
    out.copy_from_slice(&[r.success as u8 as f64, r.iterations as f64, r.restarts as f64, r.position_error, r.orientation_error, r.reason.code() as f64, r.singular as u8 as f64]);
}

#[allow(clippy::too_many_arguments)]
fn options(method: &str, tol_position: f64, tol_orientation: f64, max_iterations: Option<usize>, max_restarts: usize, seed: u64, mask: Option<[bool; 6]>, nullspace_gain: f64) -> PyResult<IkOptions> {
    Ok(IkOptions { method: IkMethod::parse(method).py()?, tol_position, tol_orientation, max_iterations, max_restarts, seed, mask: mask.unwrap_or([true; 6]), nullspace_gain })
}

#[pymethods]
impl PyModel {
    /// Solves IK for `target` (..., 16) (row-major 4×4 poses) from `q0` (..., n) or None:
    /// packed rows (..., n + 7).
    #[pyo3(signature = (target, q0, method = "auto", tol_position = 1e-10, tol_orientation = 1e-10, max_iterations = None, max_restarts = 100, seed = 0, mask = None, nullspace_gain = 1.0))]
    #[allow(clippy::too_many_arguments)]
    fn _ik<'py>(slf: &Bound<'py, Self>, target: &Bound<'py, PyAny>, q0: Option<&Bound<'py, PyAny>>, method: &str, tol_position: f64, tol_orientation: f64, max_iterations: Option<usize>, max_restarts: usize, seed: u64, mask: Option<[bool; 6]>, nullspace_gain: f64) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        let opts = options(method, tol_position, tol_orientation, max_iterations, max_restarts, seed, mask, nullspace_gain)?;
        let run = |m: &jointspace::Model, d: &mut jointspace::Data, x: &[&[f64]], out: &mut [f64]| {
            let pose = read_pose(x[0], "target")?;
            let (q, rest) = out.split_at_mut(n);
            let report = ik::solve(m, d, &pose, x.get(1).copied(), &opts, q)?;
            write_report(&report, rest);
            Ok(())
        };
        match q0 {
            Some(q0) => map_rows(slf, &[(target, "target", 16), (q0, "q0", n)], &[n + REPORT_LEN], run),
            None => map_rows(slf, &[(target, "target", 16)], &[n + REPORT_LEN], run),
        }
    }

    /// Every closed-form solution of one pose `target` (16,), nearest `q0` first:
    /// (rows (k, n + 3) = [q, singular, position_error, orientation_error], reason code).
    #[pyo3(signature = (target, q0 = None, tol_position = 1e-10, tol_orientation = 1e-10))]
    fn _ik_all<'py>(&mut self, py: Python<'py>, target: &Bound<'py, PyAny>, q0: Option<&Bound<'py, PyAny>>, tol_position: f64, tol_orientation: f64) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, usize)> {
        let n = self.model.dof();
        let t = f64_array(target, "target")?;
        let t = t.readonly();
        let pose = read_pose(t.as_slice()?, "target").py()?;
        let q0 = match q0 {
            Some(q) => Some(f64_array(q, "q0")?),
            None => None,
        };
        let q0 = q0.as_ref().map(|a| a.readonly());
        let q0_slice = match &q0 {
            Some(a) => Some(a.as_slice()?),
            None => None,
        };
        let opts = IkOptions { tol_position, tol_orientation, ..IkOptions::default() };
        let all = ik::ik_all(&self.model, &mut self.data, &pose, q0_slice, &opts).py()?;
        let out = new_array(py, &[all.len], &[n + 3]);
        for (k, row) in slice_mut(&out).chunks_exact_mut(n + 3).enumerate() {
            row[..n].copy_from_slice(all.get(k));
            row[n] = all.singular[k] as u8 as f64;
            row[n + 1] = all.position_error[k];
            row[n + 2] = all.orientation_error[k];
        }
        Ok((out, all.reason.code()))
    }

    /// IK along a path of poses `targets` (k, 16), each solution nearest the previous:
    /// packed rows (k, n + 7).
    #[pyo3(signature = (targets, q0 = None, method = "auto", tol_position = 1e-10, tol_orientation = 1e-10, max_iterations = None, max_restarts = 100, seed = 0, mask = None, nullspace_gain = 1.0))]
    #[allow(clippy::too_many_arguments)]
    fn _ik_path<'py>(&mut self, py: Python<'py>, targets: &Bound<'py, PyAny>, q0: Option<Vec<f64>>, method: &str, tol_position: f64, tol_orientation: f64, max_iterations: Option<usize>, max_restarts: usize, seed: u64, mask: Option<[bool; 6]>, nullspace_gain: f64) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.dof();
        let opts = options(method, tol_position, tol_orientation, max_iterations, max_restarts, seed, mask, nullspace_gain)?;
        let t = f64_array(targets, "targets")?;
        let t = t.readonly();
        let flat = t.as_slice()?;
        if flat.len() % 16 != 0 {
            return Err(crate::convert::to_py_err(jointspace::Error::invalid_argument("targets", "expected shape (k, 4, 4)")));
        }
        let poses: Vec<Pose> = flat.chunks_exact(16).map(|m| read_pose(m, "targets")).collect::<Result<_, _>>().py()?;
        let k = poses.len();
        let mut q = vec![0.0; k * n];
        let model = std::sync::Arc::clone(&self.model);
        let data = &mut self.data;
        let reports = py.detach(|| ik::ik_path(&model, data, &poses, q0.as_deref(), &opts, &mut q)).py()?;
        let out = new_array(py, &[k], &[n + REPORT_LEN]);
        for ((row, qk), r) in slice_mut(&out).chunks_exact_mut(n + REPORT_LEN).zip(q.chunks_exact(n)).zip(&reports) {
            row[..n].copy_from_slice(qk);
            write_report(r, &mut row[n..]);
        }
        Ok(out)
    }

    /// The closed-form family ("planar-2r", "planar-3r", "spherical-wrist", "three-parallel")
    /// and None, or None and the reason there is none.
    fn _ik_family(&self) -> (Option<&'static str>, Option<String>) {
        match ik::family(&self.model) {
            Ok(f) => (Some(f.as_str()), None),
            Err(why) => (None, Some(why)),
        }
    }
}

/// The reason messages, indexed by the packed reason code.
#[pyfunction]
pub fn ik_reasons() -> Vec<&'static str> {
    Reason::ALL.iter().map(|r| r.message()).collect()
}
