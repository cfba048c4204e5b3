//! Dynamics for Python: inverse and forward dynamics, M, V, G, C, the M-B-C-G form, friction,
//! energies, Cartesian dynamics and holding torques. All batched over `(..., n)`.

use jointspace::dynamics::cartesian::ALL_ROWS;
use jointspace::dynamics::{self, DynamicsOptions, ForwardMethod};
use nalgebra::{DMatrix, Vector3, Vector6};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::batched::{map_rows, map_rows_split};
use crate::convert::IntoPy;
use crate::kinematics::scalar_if_0d;
use crate::model::PyModel;

/// Copies a column-major matrix into a row-major output.
fn write_matrix(m: &DMatrix<f64>, out: &mut [f64]) {
    let c = m.ncols();
    for (r, row) in out.chunks_exact_mut(c).enumerate().take(m.nrows()) {
        for (j, o) in row.iter_mut().enumerate() {
            *o = m[(r, j)];
        }
    }
}

/// A float64 array returned to Python.
type Array<'py> = Bound<'py, PyArrayDyn<f64>>;

/// The K results of a call with several, as a fixed-size array.
fn results<'py, const K: usize>(parts: Vec<Array<'py>>) -> PyResult<[Array<'py>; K]> {
    parts
        .try_into()
        .map_err(|_| pyo3::exceptions::PyRuntimeError::new_err(format!("{K} results expected")))
}

fn options(
    gravity: Option<[f64; 3]>,
    wrench: Option<[f64; 6]>,
    friction: bool,
    armature: bool,
) -> DynamicsOptions {
    DynamicsOptions {
        gravity: gravity.map(Vector3::from),
        wrench: wrench.map(Vector6::from),
        friction,
        armature,
    }
}

#[pymethods]
impl PyModel {
    /// Joint torques τ for (q, qd, qdd) by recursive Newton–Euler: (n,), batched (..., n).
    ///
    /// `gravity` (3,) world frame (default: the model's), `wrench` (6,) [f; n] the tool exerts on
    /// the environment (tool frame), `friction` adds F(qd), `armature` adds η² I_m qdd.
    #[pyo3(signature = (q, qd, qdd, *, gravity = None, wrench = None, friction = false, armature = false))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        gravity: Option<[f64; 3]>,
        wrench: Option<[f64; 6]>,
        friction: bool,
        armature: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        let opts = options(gravity, wrench, friction, armature);
        map_rows(
            slf,
            &[(q, "q", n), (qd, "qd", n), (qdd, "qdd", n)],
            &[n],
            |m, w, x, out| {
                let d = &mut w.dynamics;
                out.copy_from_slice(dynamics::inverse_dynamics(m, d, x[0], x[1], x[2], &opts)?.as_slice());
                Ok(())
            },
        )
    }

    /// Per-link Newton–Euler quantities, (n, 8, 3), batched (..., n, 8, 3): rows ω, ω̇, v̇ (joint
    /// origin), v̇_C, F, N (about the centre of mass), f, n (from the parent, about the joint
    /// origin), each in joint-frame axes.
    #[pyo3(signature = (q, qd, qdd, *, gravity = None, wrench = None))]
    fn link_dynamics<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        gravity: Option<[f64; 3]>,
        wrench: Option<[f64; 6]>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        let opts = options(gravity, wrench, false, false);
        map_rows(
            slf,
            &[(q, "q", n), (qd, "qd", n), (qdd, "qdd", n)],
            &[n, 8, 3],
            |m, w, x, out| {
                let d = &mut w.dynamics;
                let links = dynamics::link_dynamics(m, d, x[0], x[1], x[2], &opts)?;
                for (i, link) in out.chunks_exact_mut(24).enumerate() {
                    let rows = [
                        &links.omega[i],
                        &links.omega_dot[i],
                        &links.acceleration[i],
                        &links.com_acceleration[i],
                        &links.inertial_force[i],
                        &links.inertial_moment[i],
                        &links.force[i],
                        &links.moment[i],
                    ];
                    for (chunk, v) in link.chunks_exact_mut(3).zip(rows) {
                        chunk.copy_from_slice(v.as_slice());
                    }
                }
                Ok(())
            },
        )
    }

    /// Mass matrix M(q), (n, n) full and symmetric, by CRBA; batched (..., n, n).
    #[pyo3(signature = (q, *, armature = false))]
    fn mass_matrix<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        armature: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        map_rows(slf, &[(q, "q", n)], &[n, n], |m, w, x, out| {
            let d = &mut w.dynamics;
            write_matrix(dynamics::mass_matrix(m, d, x[0], armature)?, out);
            Ok(())
        })
    }

    /// Gravity torques G(q), (n,), batched (..., n); `gravity` (3,) world frame.
    #[pyo3(signature = (q, *, gravity = None))]
    fn gravity<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        gravity: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        let g = gravity.map(Vector3::from);
        map_rows(slf, &[(q, "q", n)], &[n], |m, w, x, out| {
            let d = &mut w.dynamics;
            out.copy_from_slice(dynamics::gravity(m, d, x[0], g)?.as_slice());
            Ok(())
        })
    }

    /// Centrifugal and Coriolis torques V(q, qd), (n,), batched (..., n).
    fn velocity_torques<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        map_rows(slf, &[(q, "q", n), (qd, "qd", n)], &[n], |m, w, x, out| {
            let d = &mut w.dynamics;
            out.copy_from_slice(dynamics::velocity_torques(m, d, x[0], x[1])?.as_slice());
            Ok(())
        })
    }

    /// Coriolis matrix C(q, qd) (Christoffel), (n, n): C qd = V, Ṁ − 2C skew; batched.
    fn coriolis_matrix<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        map_rows(slf, &[(q, "q", n), (qd, "qd", n)], &[n, n], |m, w, x, out| {
            let d = &mut w.dynamics;
            write_matrix(dynamics::coriolis_matrix(m, d, x[0], x[1])?, out);
            Ok(())
        })
    }

    /// The course's (M, B, C, G) at q: shapes (n, n), (n, n(n−1)/2), (n, n), (n,), each with the
    /// leading batch shape of q.
    fn _mbcg<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<(Array<'py>, Array<'py>, Array<'py>, Array<'py>)> {
        let n = slf.borrow().model.dof();
        let p = n * (n - 1) / 2;
        let tails: [&[usize]; 4] = [&[n, n], &[n, p], &[n, n], &[n]];
        let parts = map_rows_split(slf, &[(q, "q", n)], &tails, |m, w, x, out| {
            let terms = dynamics::mbcg(m, &mut w.dynamics, x[0])?;
            let (mm, rest) = out.split_at_mut(n * n);
            let (b, rest) = rest.split_at_mut(n * p);
            let (c, g) = rest.split_at_mut(n * n);
            write_matrix(&terms.m, mm);
            write_matrix(&terms.b, b);
            write_matrix(&terms.c, c);
            g.copy_from_slice(terms.g.as_slice());
            Ok(())
        })?;
        let [m, b, c, g] = results(parts)?;
        Ok((m, b, c, g))
    }

    /// Friction torques F(qd) of the drives, (n,), batched (..., n).
    fn friction<'py>(
        slf: &Bound<'py, Self>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        map_rows(slf, &[(qd, "qd", n)], &[n], |m, w, x, out| {
            let d = &mut w.dynamics;
            out.copy_from_slice(dynamics::friction(m, d, x[0])?.as_slice());
            Ok(())
        })
    }

    /// Joint accelerations for torques tau at (q, qd): (n,), batched (..., n).
    /// `method` "aba" (default) or "cholesky"; options as in `inverse_dynamics`.
    #[pyo3(signature = (q, qd, tau, *, method = "aba", gravity = None, wrench = None, friction = false, armature = false))]
    #[allow(clippy::too_many_arguments)]
    fn forward_dynamics<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        method: &str,
        gravity: Option<[f64; 3]>,
        wrench: Option<[f64; 6]>,
        friction: bool,
        armature: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        let method = ForwardMethod::parse(method).py()?;
        let opts = options(gravity, wrench, friction, armature);
        map_rows(
            slf,
            &[(q, "q", n), (qd, "qd", n), (tau, "tau", n)],
            &[n],
            |m, w, x, out| {
                let d = &mut w.dynamics;
                out.copy_from_slice(
                    dynamics::forward_dynamics(m, d, x[0], x[1], x[2], method, &opts)?.as_slice(),
                );
                Ok(())
            },
        )
    }

    /// Kinetic energy ½ qdᵀ M qd (J): a float, batched (...,).
    fn kinetic_energy<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = slf.borrow().model.dof();
        let out = map_rows(slf, &[(q, "q", n), (qd, "qd", n)], &[], |m, w, x, out| {
            let d = &mut w.dynamics;
            out[0] = dynamics::kinetic_energy(m, d, x[0], x[1])?;
            Ok(())
        })?;
        scalar_if_0d(out)
    }

    /// Potential energy −Σ mᵢ gᵀ p_Cᵢ (J, zero at the world origin): a float, batched (...,).
    #[pyo3(signature = (q, *, gravity = None))]
    fn potential_energy<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        gravity: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = slf.borrow().model.dof();
        let g = gravity.map(Vector3::from);
        let out = map_rows(slf, &[(q, "q", n)], &[], |m, w, x, out| {
            let d = &mut w.dynamics;
            out[0] = dynamics::potential_energy(m, d, x[0], g)?;
            Ok(())
        })?;
        scalar_if_0d(out)
    }

    /// τ from the Euler–Lagrange equations (an independent O(n³) cross-check), (n,), batched.
    #[pyo3(signature = (q, qd, qdd, *, gravity = None))]
    fn lagrange_torques<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        gravity: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        let g = gravity.map(Vector3::from);
        map_rows(
            slf,
            &[(q, "q", n), (qd, "qd", n), (qdd, "qdd", n)],
            &[n],
            |m, w, x, out| {
                let d = &mut w.dynamics;
                out.copy_from_slice(dynamics::lagrange_torques(m, d, x[0], x[1], x[2], g)?.as_slice());
                Ok(())
            },
        )
    }

    /// (Mx, Vx, Gx) of the tool at (q, qd), world axes at the tool, on the task rows of `mask`
    /// ([x, y, z, ωx, ωy, ωz], default all six): shapes (m, m), (m,), (m,) for m rows, each with
    /// the leading batch shape of q.
    #[pyo3(signature = (q, qd, *, gravity = None, armature = false, mask = None))]
    fn _cartesian_dynamics<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        gravity: Option<[f64; 3]>,
        armature: bool,
        mask: Option<[bool; 6]>,
    ) -> PyResult<(Array<'py>, Array<'py>, Array<'py>)> {
        let n = slf.borrow().model.dof();
        let opts = options(gravity, None, false, armature);
        let mask = mask.unwrap_or(ALL_ROWS);
        let rows: Vec<usize> = (0..6).filter(|&r| mask[r]).collect();
        let m = rows.len();
        let tails: [&[usize]; 3] = [&[m, m], &[m], &[m]];
        let parts = map_rows_split(slf, &[(q, "q", n), (qd, "qd", n)], &tails, |model, w, x, out| {
            let cd = dynamics::cartesian_dynamics_masked(model, &mut w.dynamics, x[0], x[1], mask, &opts)?;
            let (mx, rest) = out.split_at_mut(m * m);
            let (vx, gx) = rest.split_at_mut(m);
            for (i, &r) in rows.iter().enumerate() {
                for (j, &c) in rows.iter().enumerate() {
                    mx[i * m + j] = cd.mx[(r, c)];
                }
                vx[i] = cd.vx[r];
                gx[i] = cd.gx[r];
            }
            Ok(())
        })?;
        let [mx, vx, gx] = results(parts)?;
        Ok((mx, vx, gx))
    }

    /// Torques holding the arm still at q while the tool exerts `wrench` [f; n] (tool frame) on
    /// the environment, against gravity: τ = Jᵀ F + G; (n,), batched (..., n) with wrench (..., 6).
    #[pyo3(signature = (q, wrench, *, gravity = None))]
    fn static_torques<'py>(
        slf: &Bound<'py, Self>,
        q: &Bound<'py, PyAny>,
        wrench: &Bound<'py, PyAny>,
        gravity: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = slf.borrow().model.dof();
        let g = gravity.map(Vector3::from);
        map_rows(
            slf,
            &[(q, "q", n), (wrench, "wrench", 6)],
            &[n],
            |m, w, x, out| {
                let d = &mut w.dynamics;
                out.copy_from_slice(dynamics::static_torques(m, d, x[0], x[1], g)?.as_slice());
                Ok(())
            },
        )
    }
}
