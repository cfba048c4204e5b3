//! Rigid-body inertial parameters (Craig ch. 6).

use nalgebra::{Matrix3, Vector3};

use super::Pose;

/// Mass (kg), centre of mass (m) and inertia tensor about the centre of mass (kg·m²) of a
/// body, both expressed in the body's frame.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Inertial {
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, axes of the body frame, kg·m².
    pub inertia: Matrix3<f64>,
}

impl Default for Inertial {
    fn default() -> Self {
        Inertial::ZERO
    }
}

impl Inertial {
    /// A massless body.
    pub const ZERO: Inertial = Inertial {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// The same body described in frame A, given ᴬT_B (`a_from_b`) with `self` in frame B:
    /// c_A = ᴬT_B c_B and I_A = R I_B Rᵀ (Craig eq. 6.29 for the rotation).
    ///
    /// ```
    /// use jointspace::spatial::{Inertial, transl};
    /// use nalgebra::{Matrix3, Vector3};
    /// let body = Inertial { mass: 2.0, com: Vector3::zeros(), inertia: Matrix3::identity() };
    /// assert_eq!(body.expressed_in(&transl(1.0, 0.0, 0.0)).com.x, 1.0);
    /// ```
    pub fn expressed_in(&self, a_from_b: &Pose) -> Inertial {
        let r = a_from_b.rotation.matrix();
        Inertial {
            mass: self.mass,
            com: a_from_b * nalgebra::Point3::from(self.com) - nalgebra::Point3::origin(),
            inertia: r * self.inertia * r.transpose(),
        }
    }
}

/// ᴬI = ᶜI + m (dᵀd 1 − d dᵀ): the inertia tensor about a point displaced by `d` (m) from the
/// centre of mass, same axes (parallel-axis theorem, Craig eq. 6.25).
///
/// ```
/// use jointspace::spatial::inertia::parallel_axis;
/// use nalgebra::{Matrix3, Vector3};
/// let shifted = parallel_axis(&Matrix3::zeros(), 2.0, &Vector3::new(0.0, 0.0, 1.5));
/// assert_eq!(shifted[(0, 0)], 4.5); // m d² about x
/// ```
pub fn parallel_axis(inertia_com: &Matrix3<f64>, mass: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    inertia_com + mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
}

/// ᶜI = ᴬI − m (dᵀd 1 − d dᵀ): the inertia tensor about the centre of mass from the one about
/// a point A, `d` = ᴬP_C (m) the centre of mass seen from A (the parallel-axis theorem backwards).
///
/// ```
/// use jointspace::spatial::inertia::{parallel_axis, parallel_axis_to_com};
/// use nalgebra::{Matrix3, Vector3};
/// let d = Vector3::new(0.1, -0.2, 0.3);
/// let about_a = parallel_axis(&Matrix3::identity(), 3.0, &d);
/// assert!((parallel_axis_to_com(&about_a, 3.0, &d) - Matrix3::identity()).abs().max() < 1e-15);
/// ```
pub fn parallel_axis_to_com(inertia_a: &Matrix3<f64>, mass: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    inertia_a - mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
}

/// ᴬI = ᴬR_B ᴮI ᴬR_Bᵀ: a tensor given in frame B's axes re-expressed in frame A's axes
/// (Craig eq. 6.29 form; `a_r_b` is ᴬR_B).
///
/// ```
/// use jointspace::spatial::{inertia::rotate_inertia, rot_z};
/// use nalgebra::Matrix3;
/// let i = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 2.0, 3.0));
/// let r = rot_z(std::f64::consts::FRAC_PI_2);
/// assert!((rotate_inertia(r.matrix(), &i)[(0, 0)] - 2.0).abs() < 1e-15); // x and y swap
/// ```
pub fn rotate_inertia(a_r_b: &Matrix3<f64>, inertia_b: &Matrix3<f64>) -> Matrix3<f64> {
    a_r_b * inertia_b * a_r_b.transpose()
}

impl Inertial {
    /// A point mass `mass` (kg) at `at` (m): zero inertia about its centre.
    ///
    /// ```
    /// let p = jointspace::spatial::Inertial::point_mass(1.0, nalgebra::Vector3::x());
    /// assert_eq!(p.inertia_about(&nalgebra::Vector3::zeros())[(2, 2)], 1.0);
    /// ```
    pub fn point_mass(mass: f64, at: Vector3<f64>) -> Inertial {
        Inertial {
            mass,
            com: at,
            inertia: Matrix3::zeros(),
        }
    }

    /// A uniform box of mass `mass` (kg) and edge lengths `w`, `l`, `h` (m) along x, y, z,
    /// centred at the origin, edges along the axes: ᶜI = m/12 diag(l² + h², w² + h², w² + l²)
    /// (Craig Example 6.2).
    ///
    /// ```
    /// let b = jointspace::spatial::Inertial::solid_box(12.0, 1.0, 2.0, 3.0);
    /// assert_eq!(b.inertia[(0, 0)], 13.0);
    /// ```
    pub fn solid_box(mass: f64, w: f64, l: f64, h: f64) -> Inertial {
        let k = mass / 12.0;
        Inertial {
            mass,
            com: Vector3::zeros(),
            inertia: Matrix3::from_diagonal(&Vector3::new(
                k * (l * l + h * h),
                k * (w * w + h * h),
                k * (w * w + l * l),
            )),
        }
    }

    /// The same uniform box with a corner at the origin and the box along +x, +y, +z (centre
    /// at (w, l, h)/2), the body of Craig Example 6.1 (Fig. 6.2); its tensor about the origin is
    /// [`Inertial::inertia_about`] the origin.
    ///
    /// ```
    /// use jointspace::spatial::Inertial;
    /// let b = Inertial::box_at_corner(12.0, 1.0, 2.0, 3.0);
    /// let i = b.inertia_about(&nalgebra::Vector3::zeros());
    /// assert!((i[(0, 0)] - 12.0 / 3.0 * (4.0 + 9.0)).abs() < 1e-12); // m/3 (l² + h²)
    /// assert!((i[(0, 1)] + 12.0 / 4.0 * 2.0).abs() < 1e-12); // −m/4 w l
    /// ```
    pub fn box_at_corner(mass: f64, w: f64, l: f64, h: f64) -> Inertial {
        Inertial {
            com: Vector3::new(w, l, h) * 0.5,
            ..Inertial::solid_box(mass, w, l, h)
        }
    }

    /// A uniform solid cylinder of mass `mass` (kg), radius `radius` and length `length` (m),
    /// axis along z, centred at the origin: I_zz = m r²/2, I_xx = I_yy = m (3r² + L²)/12.
    ///
    /// ```
    /// let c = jointspace::spatial::Inertial::solid_cylinder(2.0, 0.5, 0.0);
    /// assert_eq!(c.inertia[(2, 2)], 0.25);
    /// ```
    pub fn solid_cylinder(mass: f64, radius: f64, length: f64) -> Inertial {
        let side = mass * (3.0 * radius * radius + length * length) / 12.0;
        Inertial {
            mass,
            com: Vector3::zeros(),
            inertia: Matrix3::from_diagonal(&Vector3::new(side, side, 0.5 * mass * radius * radius)),
        }
    }

    /// A uniform solid sphere of mass `mass` (kg) and radius `radius` (m) centred at the origin:
    /// I = 2/5 m r² 1.
    ///
    /// ```
    /// let s = jointspace::spatial::Inertial::solid_sphere(5.0, 1.0);
    /// assert_eq!(s.inertia[(1, 1)], 2.0);
    /// ```
    pub fn solid_sphere(mass: f64, radius: f64) -> Inertial {
        Inertial {
            mass,
            com: Vector3::zeros(),
            inertia: Matrix3::identity() * (0.4 * mass * radius * radius),
        }
    }

    /// A thin uniform rod of mass `mass` (kg) and length `length` (m) along x, centred at the
    /// origin: I_yy = I_zz = m L²/12, I_xx = 0 (a DH link lies along its x axis).
    ///
    /// ```
    /// let r = jointspace::spatial::Inertial::rod(3.0, 2.0);
    /// assert_eq!(r.inertia[(2, 2)], 1.0);
    /// ```
    pub fn rod(mass: f64, length: f64) -> Inertial {
        let k = mass * length * length / 12.0;
        Inertial {
            mass,
            com: Vector3::zeros(),
            inertia: Matrix3::from_diagonal(&Vector3::new(0.0, k, k)),
        }
    }

    /// The same body moved by `offset` (m): the centre of mass shifts, the tensor about it
    /// does not.
    ///
    /// ```
    /// let r = jointspace::spatial::Inertial::rod(1.0, 1.0).translated(nalgebra::Vector3::new(0.5, 0.0, 0.0));
    /// assert!((r.inertia_about(&nalgebra::Vector3::zeros())[(2, 2)] - 1.0 / 3.0).abs() < 1e-15); // m L²/3
    /// ```
    pub fn translated(&self, offset: Vector3<f64>) -> Inertial {
        Inertial {
            com: self.com + offset,
            ..*self
        }
    }

    /// The tensor about `point` (m, body frame), body-frame axes, by the parallel-axis theorem
    /// ᴬI = ᶜI + m (dᵀd 1 − d dᵀ) with d = com − point (Craig eq. 6.25).
    pub fn inertia_about(&self, point: &Vector3<f64>) -> Matrix3<f64> {
        parallel_axis(&self.inertia, self.mass, &(self.com - point))
    }

    /// The body with mass `mass`, centre of mass `com` (m) and tensor `inertia_about_point`
    /// (kg·m²) about `point` (m), all in one frame: the parallel-axis theorem backwards.
    ///
    /// ```
    /// use jointspace::spatial::Inertial;
    /// use nalgebra::Vector3;
    /// let corner = Inertial::box_at_corner(2.0, 0.3, 0.2, 0.1);
    /// let about_origin = corner.inertia_about(&Vector3::zeros());
    /// let back = Inertial::from_inertia_about(2.0, corner.com, &about_origin, &Vector3::zeros());
    /// assert!((back.inertia - corner.inertia).abs().max() < 1e-15);
    /// ```
    pub fn from_inertia_about(
        mass: f64,
        com: Vector3<f64>,
        inertia_about_point: &Matrix3<f64>,
        point: &Vector3<f64>,
    ) -> Inertial {
        Inertial {
            mass,
            com,
            inertia: parallel_axis_to_com(inertia_about_point, mass, &(com - point)),
        }
    }

    /// The same body with its tensor and centre of mass re-expressed in axes rotated by
    /// `a_r_b` = ᴬR_B (self in B): I_A = R I_B Rᵀ, c_A = R c_B.
    ///
    /// ```
    /// use jointspace::spatial::{Inertial, rot_x};
    /// let c = Inertial::solid_cylinder(1.0, 0.1, 1.0).rotated(rot_x(std::f64::consts::FRAC_PI_2).matrix());
    /// assert!((c.inertia[(1, 1)] - 0.005).abs() < 1e-15); // the axis now lies along y
    /// ```
    pub fn rotated(&self, a_r_b: &Matrix3<f64>) -> Inertial {
        Inertial {
            mass: self.mass,
            com: a_r_b * self.com,
            inertia: rotate_inertia(a_r_b, &self.inertia),
        }
    }

    /// The principal moments of inertia about the centre of mass (kg·m², ascending) and the
    /// principal axes as the columns of a rotation matrix R (det +1), so that
    /// `inertia = R diag(moments) Rᵀ`.
    ///
    /// ```
    /// use jointspace::spatial::{Inertial, rot_z};
    /// let b = Inertial::solid_box(12.0, 1.0, 2.0, 3.0).rotated(rot_z(0.3).matrix());
    /// let (moments, axes) = b.principal();
    /// assert!((moments - nalgebra::Vector3::new(5.0, 10.0, 13.0)).abs().max() < 1e-12);
    /// assert!((axes * nalgebra::Matrix3::from_diagonal(&moments) * axes.transpose() - b.inertia).abs().max() < 1e-12);
    /// ```
    pub fn principal(&self) -> (Vector3<f64>, Matrix3<f64>) {
        let sym = (self.inertia + self.inertia.transpose()) * 0.5;
        let eig = nalgebra::SymmetricEigen::new(sym);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let moments = Vector3::new(
            eig.eigenvalues[order[0]],
            eig.eigenvalues[order[1]],
            eig.eigenvalues[order[2]],
        );
        let mut axes = Matrix3::from_columns(&[
            eig.eigenvectors.column(order[0]),
            eig.eigenvectors.column(order[1]),
            eig.eigenvectors.column(order[2]),
        ]);
        if axes.determinant() < 0.0 {
            axes.set_column(2, &(-axes.column(2)));
        }
        (moments, axes)
    }

    /// Checks that the parameters describe a physical body: finite mass ≥ 0, finite centre of
    /// mass, a symmetric tensor, principal moments ≥ 0 (positive semidefinite) and the triangle
    /// inequality I₁ + I₂ ≥ I₃ between them, each up to a relative tolerance of 1e-9.
    ///
    /// ```
    /// use jointspace::spatial::Inertial;
    /// assert!(Inertial::solid_box(1.0, 0.1, 0.2, 0.3).check_physical().is_ok());
    /// let mut bad = Inertial::solid_box(1.0, 0.1, 0.2, 0.3);
    /// bad.inertia[(2, 2)] = 10.0; // larger than the other two moments together
    /// assert!(bad.check_physical().unwrap_err().to_string().contains("triangle"));
    /// ```
    pub fn check_physical(&self) -> crate::error::Result<()> {
        use crate::error::Error;
        if !self.mass.is_finite() || self.mass < 0.0 {
            return Err(Error::invalid_model(format!(
                "inertial: mass {} must be finite and ≥ 0",
                self.mass
            )));
        }
        if self.com.iter().chain(self.inertia.iter()).any(|v| !v.is_finite()) {
            return Err(Error::invalid_model(
                "inertial: centre of mass and inertia tensor must be finite",
            ));
        }
        let scale = self.inertia.abs().max();
        let tol = 1e-9 * scale.max(f64::MIN_POSITIVE);
        let asym = (self.inertia - self.inertia.transpose()).abs().max();
        if asym > tol {
            return Err(Error::invalid_model(format!(
                "inertia tensor is not symmetric (largest |I − Iᵀ| entry {asym:.3e}); give I_xy = I_yx etc."
            )));
        }
        let (m, _) = self.principal();
        if m[0] < -tol {
            return Err(Error::invalid_model(format!(
                "inertia tensor is not positive semidefinite: principal moments ({:.6e}, {:.6e}, {:.6e}); products of inertia are too large for the moments",
                m[0], m[1], m[2]
            )));
        }
        if m[0] + m[1] < m[2] - tol {
            return Err(Error::invalid_model(format!(
                "inertia tensor violates the triangle inequality: principal moments {:.6e} + {:.6e} < {:.6e}; no rigid body has these moments",
                m[0], m[1], m[2]
            )));
        }
        Ok(())
    }
}
