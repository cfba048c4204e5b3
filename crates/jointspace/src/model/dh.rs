//! Denavit–Hartenberg tables in the standard and in Craig's modified convention (Craig §3.4).
//!
//! - Standard (distal): ⁱ⁻¹Tᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ), frame {i} at the distal end of link i.
//! - Modified (Craig, proximal): ⁱ⁻¹Tᵢ = Rx(αᵢ₋₁) Tx(aᵢ₋₁) Rz(θᵢ) Tz(dᵢ) (Craig eq. 3.6);
//!   a row holds (aᵢ₋₁, αᵢ₋₁, dᵢ, θᵢ).
//!
//! The joint variable q is added to `theta` for a revolute joint and to `d` for a prismatic
//! one, so `theta` (or `d`) is the joint offset: one number never means two things.

use std::fmt;

use super::{Drive, Joint, JointKind, Limits, Model, ModelBuilder};
use crate::error::{Error, Result};
use crate::spatial::{Inertial, Pose, rot_x, rot_z, transl};

/// Which DH convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum DhConvention {
    /// ⁱ⁻¹Tᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ).
    Standard,
    /// Craig's ⁱ⁻¹Tᵢ = Rx(αᵢ₋₁) Tx(aᵢ₋₁) Rz(θᵢ) Tz(dᵢ).
    Modified,
}

impl DhConvention {
    /// `"standard"` or `"modified"`.
    pub fn as_str(self) -> &'static str {
        match self {
            DhConvention::Standard => "standard",
            DhConvention::Modified => "modified",
        }
    }

    /// Parses `"standard"`/`"sdh"`/`"dh"` or `"modified"`/`"mdh"`/`"craig"`.
    pub fn parse(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "standard" | "sdh" | "dh" => Ok(DhConvention::Standard),
            "modified" | "mdh" | "craig" => Ok(DhConvention::Modified),
            _ => Err(Error::unknown_name("DH convention", s, ["standard", "modified"])),
        }
    }
}

/// One row of a DH table: one joint and the link it moves.
///
/// Lengths in m, angles in rad. In the modified convention `a` and `alpha` are aᵢ₋₁, αᵢ₋₁.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DhRow {
    /// Link length a, m.
    pub a: f64,
    /// Link twist α, rad.
    pub alpha: f64,
    /// Link offset d, m (the offset of q for a prismatic joint).
    pub d: f64,
    /// Joint angle θ, rad (the offset of q for a revolute joint).
    pub theta: f64,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Joint limits.
    pub limits: Limits,
    /// Mass, centre of mass and inertia about it, in the row's link frame {i}.
    pub inertial: Inertial,
    /// Friction and drive train.
    pub drive: Drive,
}

impl DhRow {
    /// A revolute row with unlimited range and no mass.
    pub fn revolute(a: f64, alpha: f64, d: f64, theta: f64) -> Self {
        DhRow {
            a,
            alpha,
            d,
            theta,
            kind: JointKind::Revolute,
            limits: Limits::default(),
            inertial: Inertial::ZERO,
            drive: Drive::default(),
        }
    }

    /// A prismatic row with unlimited range and no mass.
    pub fn prismatic(a: f64, alpha: f64, d: f64, theta: f64) -> Self {
        DhRow {
            kind: JointKind::Prismatic,
            ..DhRow::revolute(a, alpha, d, theta)
        }
    }

    /// The same row with position limits `[lower, upper]`.
    pub fn limits(mut self, lower: f64, upper: f64) -> Self {
        self.limits.lower = lower;
        self.limits.upper = upper;
        self
    }

    /// The same row with a link of mass `mass` (kg), centre of mass `com` (m, link frame) and
    /// inertia `inertia` about the centre of mass (kg·m², link-frame axes), given row-major.
    pub fn inertial(mut self, mass: f64, com: [f64; 3], inertia: [f64; 9]) -> Self {
        self.inertial = Inertial {
            mass,
            com: com.into(),
            inertia: nalgebra::Matrix3::from_row_slice(&inertia),
        };
        self
    }

    /// The same row with the given friction and drive parameters.
    pub fn drive(mut self, drive: Drive) -> Self {
        self.drive = drive;
        self
    }

    /// ⁱ⁻¹Tᵢ of this row at joint value `q`.
    pub fn transform(&self, convention: DhConvention, q: f64) -> Pose {
        let (theta, d) = match self.kind {
            JointKind::Revolute => (self.theta + q, self.d),
            JointKind::Prismatic => (self.theta, self.d + q),
        };
        match convention {
            DhConvention::Standard => {
                Pose::from_parts(nalgebra::Translation3::identity(), rot_z(theta))
                    * transl(0.0, 0.0, d)
                    * transl(self.a, 0.0, 0.0)
                    * Pose::from_parts(nalgebra::Translation3::identity(), rot_x(self.alpha))
            }
            DhConvention::Modified => {
                Pose::from_parts(nalgebra::Translation3::identity(), rot_x(self.alpha))
                    * transl(self.a, 0.0, 0.0)
                    * Pose::from_parts(nalgebra::Translation3::identity(), rot_z(theta))
                    * transl(0.0, 0.0, d)
            }
        }
    }

    fn check(&self, i: usize) -> Result<()> {
        for (name, v) in [
            ("a", self.a),
            ("alpha", self.alpha),
            ("d", self.d),
            ("theta", self.theta),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid_model(format!(
                    "DH row {}: {name} = {v} is not finite",
                    i + 1
                )));
            }
        }
        Ok(())
    }
}

/// A DH table: the convention and one row per joint, for a serial chain.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DhTable {
    /// Standard or modified.
    pub convention: DhConvention,
    /// One row per joint, base to tip.
    pub rows: Vec<DhRow>,
}

impl DhTable {
    /// A table in `convention` with `rows`.
    pub fn new(convention: DhConvention, rows: Vec<DhRow>) -> Self {
        DhTable { convention, rows }
    }

    /// Compiles the table to a [`Model`] called `name` with joints `joint1..jointn`: every
    /// row becomes a constant placement followed by a motion about/along local z, with the
    /// DH frame {i} kept as the link frame.
    ///
    /// ```
    /// use jointspace::model::{DhConvention, DhRow, DhTable};
    /// let table = DhTable::new(DhConvention::Modified, vec![DhRow::revolute(0.0, 0.0, 0.0, 0.0), DhRow::revolute(1.0, 0.0, 0.0, 0.0)]);
    /// assert_eq!(table.to_model("2R").unwrap().dof(), 2);
    /// ```
    pub fn to_model(&self, name: &str) -> Result<Model> {
        self.builder(name)?.build()
    }

    /// Like [`DhTable::to_model`], but returns the builder so a caller can add base, tool,
    /// configurations and a source before building.
    pub fn builder(&self, name: &str) -> Result<ModelBuilder> {
        if self.rows.is_empty() {
            return Err(Error::invalid_model("DH table has no rows"));
        }
        let mut builder = ModelBuilder::new(name).dh(self.clone());
        let mut previous_link_frame = Pose::identity();
        for (i, row) in self.rows.iter().enumerate() {
            row.check(i)?;
            // The constant part of the row, written as ᵖT_joint · motion(q) · link_frame.
            let constant_z = Pose::from_parts(nalgebra::Translation3::new(0.0, 0.0, row.d), rot_z(row.theta));
            let (placement, link_frame) = match self.convention {
                DhConvention::Standard => (
                    previous_link_frame * constant_z,
                    Pose::from_parts(nalgebra::Translation3::new(row.a, 0.0, 0.0), rot_x(row.alpha)),
                ),
                DhConvention::Modified => (
                    Pose::from_parts(nalgebra::Translation3::identity(), rot_x(row.alpha))
                        * transl(row.a, 0.0, 0.0)
                        * constant_z,
                    Pose::identity(),
                ),
            };
            previous_link_frame = link_frame;
            let joint = Joint {
                name: format!("joint{}", i + 1),
                kind: row.kind,
                parent: i.checked_sub(1),
                placement,
                link_frame,
                limits: row.limits,
                drive: row.drive,
            };
            builder = builder.joint(joint, row.inertial);
        }
        Ok(builder)
    }
}

impl fmt::Display for DhTable {
    /// A table with headers that name the convention's indices, angles in degrees.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (title, headers) = match self.convention {
            DhConvention::Standard => (
                "standard DH: T = Rz(θ_j) Tz(d_j) Tx(a_j) Rx(α_j)",
                ["j", "θ_j (deg)", "d_j (m)", "a_j (m)", "α_j (deg)"],
            ),
            DhConvention::Modified => (
                "modified DH (Craig): T = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)",
                ["i", "α_{i-1} (deg)", "a_{i-1} (m)", "θ_i (deg)", "d_i (m)"],
            ),
        };
        writeln!(f, "{title}")?;
        writeln!(
            f,
            "{:>3} {:>14} {:>12} {:>14} {:>12}  {:<9} {:>22}",
            headers[0], headers[1], headers[2], headers[3], headers[4], "joint", "limits"
        )?;
        for (i, r) in self.rows.iter().enumerate() {
            let deg = f64::to_degrees;
            // The joint variable's entry reads "q2", "q2 - 90.0000" or "q3 + 0.1500".
            let cell = |is_var: bool, v: f64| match (is_var, v == 0.0) {
                (false, _) => format!("{v:.4}"),
                (true, true) => format!("q{}", i + 1),
                (true, false) => format!("q{} {} {:.4}", i + 1, if v < 0.0 { '-' } else { '+' }, v.abs()),
            };
            let theta = cell(r.kind == JointKind::Revolute, deg(r.theta));
            let d = cell(r.kind == JointKind::Prismatic, r.d);
            let limits = if r.limits.lower.is_finite() || r.limits.upper.is_finite() {
                match r.kind {
                    JointKind::Revolute => {
                        format!("[{:.1}, {:.1}] deg", deg(r.limits.lower), deg(r.limits.upper))
                    }
                    JointKind::Prismatic => format!("[{:.3}, {:.3}] m", r.limits.lower, r.limits.upper),
                }
            } else {
                "none".to_owned()
            };
            let cells = match self.convention {
                DhConvention::Standard => [theta, d, format!("{:.4}", r.a), format!("{:.4}", deg(r.alpha))],
                DhConvention::Modified => [format!("{:.4}", deg(r.alpha)), format!("{:.4}", r.a), theta, d],
            };
            writeln!(
                f,
                "{:>3} {:>14} {:>12} {:>14} {:>12}  {:<9} {:>22}",
                i + 1,
                cells[0],
                cells[1],
                cells[2],
                cells[3],
                r.kind.as_str(),
                limits
            )?;
        }
        Ok(())
    }
}

impl DhTable {
    /// The same kinematic chain in the other convention, with the constant transforms left
    /// over: returns `(table, base, tool)` such that `base · FK_table(q) · tool` equals this
    /// table's FK for every q. Inertial parameters are re-expressed in the new link frames.
    ///
    /// Standard → modified regroups Rz Tz | Tx Rx | Rz Tz | … as Rz Tz | Rx Tx Rz Tz | …, so
    /// row i of the result takes (aᵢ₋₁, αᵢ₋₁) from row i − 1 and the last (aₙ, αₙ) becomes the
    /// tool; modified → standard moves the first (a₀, α₀) into the base.
    ///
    /// ```
    /// use jointspace::model::{zoo, DhConvention};
    /// let table = zoo::puma560().unwrap().dh().unwrap().clone();
    /// let (modified, base, tool) = table.converted(DhConvention::Modified);
    /// assert_eq!(modified.rows[2].a, table.rows[1].a);
    /// # let _ = (base, tool);
    /// ```
    pub fn converted(&self, convention: DhConvention) -> (DhTable, Pose, Pose) {
        let twist =
            |a: f64, alpha: f64| Pose::from_parts(nalgebra::Translation3::new(a, 0.0, 0.0), rot_x(alpha));
        let n = self.rows.len();
        if convention == self.convention || n == 0 {
            return (self.clone(), Pose::identity(), Pose::identity());
        }
        let mut rows = self.rows.clone();
        match self.convention {
            DhConvention::Standard => {
                // Frame {i}_std = {i}_mod · Tx(aᵢ)Rx(αᵢ).
                for i in 0..n {
                    let (a, alpha) = if i == 0 {
                        (0.0, 0.0)
                    } else {
                        (self.rows[i - 1].a, self.rows[i - 1].alpha)
                    };
                    rows[i].a = a;
                    rows[i].alpha = alpha;
                    rows[i].inertial = self.rows[i]
                        .inertial
                        .expressed_in(&twist(self.rows[i].a, self.rows[i].alpha));
                }
                let last = &self.rows[n - 1];
                (
                    DhTable::new(convention, rows),
                    Pose::identity(),
                    twist(last.a, last.alpha),
                )
            }
            DhConvention::Modified => {
                // Frame {i}_mod = {i}_std · (Tx(aᵢ)Rx(αᵢ))⁻¹ with (aᵢ, αᵢ) from modified row i + 1.
                for i in 0..n {
                    let (a, alpha) = if i + 1 < n {
                        (self.rows[i + 1].a, self.rows[i + 1].alpha)
                    } else {
                        (0.0, 0.0)
                    };
                    rows[i].a = a;
                    rows[i].alpha = alpha;
                    rows[i].inertial = self.rows[i].inertial.expressed_in(&twist(a, alpha).inverse());
                }
                (
                    DhTable::new(convention, rows),
                    twist(self.rows[0].a, self.rows[0].alpha),
                    Pose::identity(),
                )
            }
        }
    }
}
