//! Choosing among closed-form solutions: verification by forward kinematics, the 2π shift
//! of each revolute joint that fits its limits, and sorting by distance to a reference.

use super::analytic::{Candidates, MAX_JOINTS};
use super::{AnalyticSolutions, IkOptions, Reason};
use crate::kinematics::forward::serial_tool_pose;
use crate::model::{Joint, JointKind, Model};
use crate::spatial::axis_angle::asin_small;
use crate::spatial::Pose;

/// Circular distance between joint vectors: revolute differences wrapped to [−π, π],
/// prismatic ones plain; the Euclidean norm of those.
///
/// ```
/// use jointspace::{ik::circular_distance, model::zoo};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// assert!((circular_distance(&arm, &[3.1, 0.0], &[-3.1, 0.0]) - (std::f64::consts::TAU - 6.2)).abs() < 1e-12);
/// ```
pub fn circular_distance(model: &Model, a: &[f64], b: &[f64]) -> f64 {
    model
        .joints()
        .iter()
        .zip(a.iter().zip(b))
        .map(|(j, (x, y))| joint_difference(j, *x, *y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Moves each revolute value of `q` by the multiple of 2π that lies inside its limits and is
/// nearest `reference`; false if some joint has no value inside its limits.
///
/// ```
/// use jointspace::{ik::fit_into_limits, model::zoo};
/// let puma = zoo::puma560().unwrap(); // joint 6 has limits ±266°
/// let mut q = [0.0, 0.5, -0.5, 0.0, 0.0, 3.0];
/// assert!(fit_into_limits(&puma, &mut q, &[0.0, 0.5, -0.5, 0.0, 0.0, -3.0]));
/// assert!((q[5] - (3.0 - std::f64::consts::TAU)).abs() < 1e-12);
/// ```
pub fn fit_into_limits(model: &Model, q: &mut [f64], reference: &[f64]) -> bool {
    const TOL: f64 = 1e-12;
    let tau = std::f64::consts::TAU;
    for ((v, j), r) in q.iter_mut().zip(model.joints()).zip(reference) {
        let (l, u) = (j.limits.lower, j.limits.upper);
        if j.kind == JointKind::Revolute && (r - *v).abs() <= std::f64::consts::PI && *v >= l && *v <= u {
            continue; // the usual case: inside, and already the shift nearest the reference
        }
        if j.kind == JointKind::Prismatic {
            if !j.limits.contains(*v, TOL) {
                return false;
            }
            *v = v.clamp(l, u);
            continue;
        }
        // the shift nearest the reference, then the nearest ones that fit
        let gap = r - *v;
        let mut best = if gap.abs() <= std::f64::consts::PI { *v } else { *v + (gap / tau).round() * tau };
        if !j.limits.contains(best, TOL) {
            let up = best + tau;
            let down = best - tau;
            let mut choice = None;
            for c in [down, up] {
                if j.limits.contains(c, TOL) && choice.is_none_or(|x: f64| (c - r).abs() < (x - r).abs()) {
                    choice = Some(c);
                }
            }
            if choice.is_none() {
                // far from the reference: the lowest fitting shift, if any
                let k = ((l - *v) / tau).ceil();
                let c = *v + k * tau;
                if j.limits.contains(c, TOL) {
                    choice = Some(c);
                }
            }
            match choice {
                Some(c) => best = c,
                None => return false,
            }
        }
        *v = best.clamp(l, u);
    }
    true
}

/// Whether two joint vectors are the same configuration: every joint within 1e-9 (revolute
/// joints on the circle); stops at the first joint that differs.
fn same_solution(model: &Model, a: &[f64], b: &[f64]) -> bool {
    model.joints().iter().zip(a.iter().zip(b)).all(|(j, (x, y))| joint_difference(j, *x, *y).abs() < 1e-9)
}

/// x − y for one joint: wrapped to [−π, π] for a revolute joint, plain for a prismatic one.
fn joint_difference(joint: &Joint, x: f64, y: f64) -> f64 {
    if joint.kind == JointKind::Revolute { super::analytic::wrap(x - y) } else { x - y }
}

/// Position error ‖p_T − p‖ (m) and orientation error θ (rad, the angle of R_Tᵀ R) of `actual`
/// against `target`; θ = 0 when `position_only`. θ comes from the chord: ‖R_T − R‖_F² =
/// 2 tr(I − R_Tᵀ R) = 8 sin²(θ/2), so θ = 2 asin(‖R_T − R‖_F / √8) — no matrix product or
/// logarithm per candidate. Accurate to rounding for the small errors it verifies; near
/// θ = π (where asin is ill-conditioned) to about 1e-8 rad.
fn pose_error(target: &Pose, actual: &Pose, position_only: bool) -> (f64, f64) {
    let position = (target.translation.vector - actual.translation.vector).norm();
    if position_only {
        return (position, 0.0);
    }
    let half_sin = ((target.rotation.matrix() - actual.rotation.matrix()).norm() / 8f64.sqrt()).min(1.0);
    let half = if half_sin < 1e-3 { asin_small(half_sin) } else { libm::asin(half_sin) };
    (position, 2.0 * half)
}

/// Verifies each candidate by FK (within the options' tolerances; the position only when
/// `position_only`), fits it into the limits nearest `q0` (zero if `None`), drops duplicates,
/// sorts by distance.
pub(crate) fn verify_and_sort(model: &Model, target: &Pose, q0: Option<&[f64]>, opts: &IkOptions, cands: &Candidates, position_only: bool) -> AnalyticSolutions {
    let n = model.dof();
    let mut reference = [0.0; MAX_JOINTS];
    if let Some(q0) = q0 {
        reference[..n].copy_from_slice(q0);
    }
    let mut out = AnalyticSolutions { n, len: 0, q: [[0.0; MAX_JOINTS]; 8], singular: [false; 8], position_error: [0.0; 8], orientation_error: [0.0; 8], reason: Reason::Unreachable };
    let mut distance = [0.0; 8];
    let mut world = [Pose::identity(); MAX_JOINTS];
    let mut verified = 0;
    for k in 0..cands.len {
        let mut q = cands.q[k];
        // Candidates come in branches sharing their first joints: the frames of the joints
        // before the first one that differs from the previous candidate are still valid.
        let first = if k == 0 { 0 } else { (0..n).find(|&i| cands.q[k][i] != cands.q[k - 1][i]).unwrap_or(n) };
        let tool = serial_tool_pose(model, &mut world, &cands.turns[k], &q, first);
        let (position_error, orientation_error) = pose_error(target, &tool, position_only);
        if !(position_error <= opts.tol_position && orientation_error <= opts.tol_orientation) {
            continue;
        }
        verified += 1;
        if !fit_into_limits(model, &mut q[..n], &reference[..n]) {
            continue;
        }
        if (0..out.len).any(|i| same_solution(model, &out.q[i][..n], &q[..n])) {
            continue;
        }
        let d = circular_distance(model, &q[..n], &reference[..n]);
        // insertion sort by distance
        let mut i = out.len;
        while i > 0 && distance[i - 1] > d {
            out.q[i] = out.q[i - 1];
            out.singular[i] = out.singular[i - 1];
            out.position_error[i] = out.position_error[i - 1];
            out.orientation_error[i] = out.orientation_error[i - 1];
            distance[i] = distance[i - 1];
            i -= 1;
        }
        out.q[i] = q;
        out.singular[i] = cands.singular[k];
        out.position_error[i] = position_error;
        out.orientation_error[i] = orientation_error;
        distance[i] = d;
        out.len += 1;
    }
    out.reason = if out.len > 0 {
        Reason::ClosedForm
    } else if verified > 0 {
        Reason::JointLimits
    } else {
        Reason::Unreachable
    };
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{axis_angle::rodrigues, transl};
    use nalgebra::Vector3;

    /// The chord formula gives the rotation angle that produced the error, from 1e-9 rad up
    /// to near π, and the plain distance between the origins.
    #[test]
    fn pose_error_is_the_angle_and_the_distance() {
        let k = Vector3::new(0.3, -0.4, 0.8).normalize();
        let target = transl(0.2, -0.1, 0.5) * Pose::from_parts(Default::default(), rodrigues(&Vector3::new(1.0, 2.0, 0.5).normalize(), 0.9));
        for theta in [1e-9, 1e-5, 9e-4, 0.3, 2.0, 3.1] {
            let actual = target * Pose::from_parts(nalgebra::Translation3::new(0.0, 0.03, -0.04), rodrigues(&k, theta));
            let (p, o) = pose_error(&target, &actual, false);
            assert!((p - 0.05).abs() < 1e-15, "{p}");
            assert!((o - theta).abs() < 1e-15_f64.max(1e-13 * theta), "θ = {theta}: {o}");
            assert_eq!(pose_error(&target, &actual, true).1, 0.0);
        }
    }
}
