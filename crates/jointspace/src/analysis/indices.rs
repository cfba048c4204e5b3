//! Workspace attributes of a design (Craig §8.5, the course's "Task requirements"): the length
//! sum L = Σ (aᵢ₋₁ + dᵢ) over Craig's modified DH table and the structural length index
//! Q_L = L / ∛W.

use crate::error::{Error, Result, joint_label};
use crate::model::dh_from_axes::dh_of_model;
use crate::model::{DhConvention, DhTable, JointKind, Model};

/// The length sum of a model and its terms (see [`length_sum`]), m.
#[derive(Debug, Clone, PartialEq)]
pub struct LengthSum {
    /// Term i: |aᵢ₋₁| + |dᵢ| (revolute) or |aᵢ₋₁| + travel (prismatic), m, length n.
    pub terms: Vec<f64>,
    /// Craig's L = Σ terms, m.
    pub table: f64,
    /// Distance from the origin of the last modified frame {n} to the tool point, m: the last
    /// link's length beyond the table (l₂ of the planar 2R, aₙ of a standard table).
    pub tool: f64,
    /// `table + tool`, m: the linkage's length from the base to the tool point.
    pub total: f64,
}

/// The length sum L = Σᵢ (aᵢ₋₁ + dᵢ) over Craig's modified DH table (Craig §8.5,
/// "Quantitative measures of workspace attributes"; course §10).
///
/// Which table: the model's own ([`Model::dh`]) when it was built from one, converted to the
/// modified convention when it is standard ([`DhTable::converted`], which moves the last aₙ
/// into the tool); for a model without a table (URDF, by hand) the table derived from the
/// joint axes by Craig's procedure ([`dh_of_model`], Python's `robot.dh_table("modified")`),
/// whose d₁ lives in the base: it is taken back as the distance along axis 1 from the base
/// origin to frame {1}.
///
/// How terms count, as material: absolute values |aᵢ₋₁|, |dᵢ| (a sign or a θ offset says
/// where a link points, not how long it is); a prismatic joint's dᵢ counts as its travel
/// upper − lower (Craig: "for prismatic joints, dᵢ must here be interpreted as a constant
/// equal to the length of travel between the joint-travel limits"), and its constant offset
/// not at all. The tool is reported apart: `table` is Craig's L, `total` adds the tool
/// point's distance from frame {n}, which makes L independent of the convention.
///
/// Errors: a prismatic joint with an infinite limit; a model that is not a serial chain.
///
/// ```
/// use jointspace::{model::zoo, analysis::length_sum};
/// let l = length_sum(&zoo::planar_2r(1.0, 0.5).unwrap()).unwrap();
/// assert_eq!((l.table, l.tool, l.total), (1.0, 0.5, 1.5));
/// ```
pub fn length_sum(model: &Model) -> Result<LengthSum> {
    let (table, tool, d1) = match model.dh() {
        // joint frame i is the modified frame {i} for either convention
        Some(t) => (
            t.converted(DhConvention::Modified).0,
            model.tip_from_joint().translation.vector.norm(),
            None,
        ),
        None => {
            let derived = dh_of_model(model, DhConvention::Modified)?;
            let rel = model.base().inverse() * derived.base;
            let axis1 = rel.rotation.matrix().column(2).into_owned();
            let d1 = rel.translation.vector.dot(&axis1).abs();
            (derived.table, derived.tool.translation.vector.norm(), Some(d1))
        }
    };
    let terms = terms(model, &table, d1)?;
    let sum: f64 = terms.iter().sum();
    Ok(LengthSum {
        terms,
        table: sum,
        tool,
        total: sum + tool,
    })
}

fn terms(model: &Model, table: &DhTable, d1: Option<f64>) -> Result<Vec<f64>> {
    let mut terms = Vec::with_capacity(table.rows.len());
    for (i, (row, joint)) in table.rows.iter().zip(model.joints()).enumerate() {
        let d = match row.kind {
            JointKind::Revolute => match (i, d1) {
                (0, Some(d1)) => d1 + row.d.abs(),
                _ => row.d.abs(),
            },
            JointKind::Prismatic => {
                let travel = row.limits.upper - row.limits.lower;
                if !travel.is_finite() {
                    return Err(Error::invalid_argument(
                        "model",
                        format!(
                            "{} is prismatic with limits [{}, {}]: the length sum counts its travel; give it finite limits",
                            joint_label(i, &joint.name),
                            row.limits.lower,
                            row.limits.upper
                        ),
                    ));
                }
                travel
            }
        };
        terms.push(row.a.abs() + d);
    }
    Ok(terms)
}

/// The structural length index Q_L = L / ∛W of a spatial arm with length sum `length` (m) and
/// workspace volume `volume` (m³) (Craig eq. 8.2; Craig's examples: a Cartesian arm of three
/// equal travels l has Q_L = 3l/∛(l³) = 3, an articulated arm of two links l about 0.62).
/// Smaller is better: less linkage for the same workspace.
///
/// Errors: a length or volume that is not finite and > 0.
///
/// ```
/// let q = jointspace::analysis::structural_length_index(3.0, 1.0).unwrap();
/// assert_eq!(q, 3.0);
/// ```
pub fn structural_length_index(length: f64, volume: f64) -> Result<f64> {
    check_positive("length", length, "m")?;
    check_positive("volume", volume, "m³")?;
    Ok(length / volume.cbrt())
}

/// The planar structural length index Q_L = L / √A of an arm moving in a plane, with length
/// sum `length` (m) and workspace area `area` (m²): the same dimensionless ratio as
/// [`structural_length_index`] with W's cube root replaced by A's square root.
///
/// Errors: a length or area that is not finite and > 0.
///
/// ```
/// use std::f64::consts::PI;
/// // a 2R arm with l₁ = l₂ = 1 sweeps a disc of radius 2
/// let q = jointspace::analysis::structural_length_index_planar(2.0, PI * 4.0).unwrap();
/// assert!((q - 1.0 / PI.sqrt()).abs() < 1e-15);
/// ```
pub fn structural_length_index_planar(length: f64, area: f64) -> Result<f64> {
    check_positive("length", length, "m")?;
    check_positive("area", area, "m²")?;
    Ok(length / area.sqrt())
}

fn check_positive(name: &str, v: f64, unit: &str) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid_argument(
            name,
            format!("{v} {unit} must be finite and > 0"),
        ))
    }
}
