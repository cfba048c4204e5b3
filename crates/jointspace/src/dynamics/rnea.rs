//! Inverse dynamics by the recursive Newton–Euler algorithm, as Craig states it (§6.5,
//! eq. 6.45–6.53), for revolute and prismatic joints on a kinematic tree.

use nalgebra::{DVector, Vector3};

use super::{DynamicsOptions, DynamicsWorkspace, along_axis};
use crate::error::{Result, check_vector};
use crate::kinematics::forward::placed_motion;
use crate::model::{JointKind, Model};
use crate::spatial::{Act, Force, Pose};

/// The per-link quantities of the Newton–Euler passes (Craig §6.5), each of length n, in joint
/// frame i's axes, about joint frame i's origin unless said otherwise.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonEulerLinks {
    /// ⁱωᵢ: angular velocity of link i, rad/s (eq. 6.45).
    pub omega: Vec<Vector3<f64>>,
    /// ⁱω̇ᵢ: angular acceleration of link i, rad/s² (eq. 6.46).
    pub omega_dot: Vec<Vector3<f64>>,
    /// ⁱv̇ᵢ: classical linear acceleration of joint frame i's origin, m/s², including −g
    /// (eq. 6.47).
    pub acceleration: Vec<Vector3<f64>>,
    /// ⁱv̇_Cᵢ: linear acceleration of link i's centre of mass, m/s², including −g (eq. 6.48).
    pub com_acceleration: Vec<Vector3<f64>>,
    /// ⁱFᵢ = m v̇_C: inertial force of link i, N (eq. 6.49).
    pub inertial_force: Vec<Vector3<f64>>,
    /// ⁱNᵢ = ᶜI ω̇ + ω × ᶜI ω: inertial moment of link i about its centre of mass, N·m
    /// (eq. 6.50).
    pub inertial_moment: Vec<Vector3<f64>>,
    /// ⁱfᵢ: force exerted on link i by its parent, N (eq. 6.51).
    pub force: Vec<Vector3<f64>>,
    /// ⁱnᵢ: moment exerted on link i by its parent, N·m (eq. 6.52).
    pub moment: Vec<Vector3<f64>>,
}

impl NewtonEulerLinks {
    /// Zeros for n links.
    pub fn new(n: usize) -> NewtonEulerLinks {
        let v3 = vec![Vector3::zeros(); n];
        NewtonEulerLinks {
            omega: v3.clone(),
            omega_dot: v3.clone(),
            acceleration: v3.clone(),
            com_acceleration: v3.clone(),
            inertial_force: v3.clone(),
            inertial_moment: v3.clone(),
            force: v3.clone(),
            moment: v3,
        }
    }
}

/// Joint torques τ (N·m or N, length n) that produce `qdd` at (`q`, `qd`), with what `options`
/// adds: gravity, a tool wrench, friction F(q̇) and rotor inertia η² I_m q̈.
///
/// `q` rad or m, `qd` rad/s or m/s, `qdd` rad/s² or m/s², each length n. Outward, per joint
/// frame i with parent p (Craig eq. 6.45–6.50, 6.47 with the 2 ω × ḋ ẑ term for a prismatic
/// joint), from ⁰ω = 0, ⁰v̇ = −⁰g; inward, children summed (eq. 6.51–6.53). The per-link
/// quantities of the same passes are [`link_dynamics`].
///
/// ```
/// use jointspace::{model::zoo, dynamics::{inverse_dynamics, DynamicsOptions, DynamicsWorkspace}};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap(); // 1 kg at each link end, horizontal plane
/// let mut ws = DynamicsWorkspace::new(&arm);
/// // q̈₁ = 1 rad/s² with the arm stretched: τ₁ = (1·1² + 1·2²) = 5 N·m.
/// let tau = inverse_dynamics(&arm, &mut ws, &[0.0, 0.0], &[0.0, 0.0], &[1.0, 0.0], &DynamicsOptions::default())
///     .unwrap();
/// assert!((tau[0] - 5.0).abs() < 1e-12);
/// ```
pub fn inverse_dynamics<'w>(
    model: &Model,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    options: &DynamicsOptions,
) -> Result<&'w DVector<f64>> {
    ws.check_model(model)?;
    model.check_q("q", q)?;
    model.check_q("qd", qd)?;
    inverse_dynamics_checked_state(model, ws, q, qd, qdd, options)
}

/// [`inverse_dynamics`] for a state the caller has checked: `ws` made for `model`, `q` and
/// `qd` of length n and finite (a controller that checked its inputs, as
/// [`crate::control::ComputedTorque`] does). q̈ and the options are still checked, with the
/// same errors. Inlined into [`inverse_dynamics`], which adds the skipped checks in front.
///
/// Gain: a simulated RK4 step of computed-torque control on the Panda 46,581 → 46,414
/// instructions (−0.4 %, callgrind; one command a step); an
/// [`inverse_dynamics`] call unchanged.
#[inline(always)]
pub(crate) fn inverse_dynamics_checked_state<'w>(
    model: &Model,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    options: &DynamicsOptions,
) -> Result<&'w DVector<f64>> {
    debug_assert!(ws.check_model(model).is_ok() && q.len() == model.dof() && qd.len() == model.dof());
    model.check_q("qdd", qdd)?;
    options.check()?;
    local_transforms(model, &mut ws.data.joint_local, q);
    newton_euler(
        model,
        &ws.data.joint_local,
        &mut ws.links,
        Some(qd),
        Some(qdd),
        &options.base_gravity(model),
        options.tool_wrench().as_ref(),
        ws.tau.as_mut_slice(),
    );
    add_drive_terms(model, &mut ws.tau, qd, Some(qdd), options);
    Ok(&ws.tau)
}

/// [`inverse_dynamics`] with the default [`DynamicsOptions`] (the model's gravity; no wrench,
/// friction or armature), Pinocchio's `rnea`.
///
/// ```
/// use jointspace::{model::zoo, dynamics::{rnea, DynamicsWorkspace}};
/// let puma = zoo::puma560().unwrap();
/// let mut ws = DynamicsWorkspace::new(&puma);
/// let tau = rnea(&puma, &mut ws, &[0.0; 6], &[0.0; 6], &[0.0; 6]).unwrap();
/// assert!(tau[1].abs() > 1.0); // the shoulder holds the arm against gravity
/// ```
pub fn rnea<'w>(
    model: &Model,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'w DVector<f64>> {
    inverse_dynamics(model, ws, q, qd, qdd, &DynamicsOptions::default())
}

/// The per-link quantities ω, ω̇, v̇, v̇_C, F, N, f, n of [`inverse_dynamics`]'s two passes at
/// (`q`, `qd`, `qdd`) with `options`' gravity and tool wrench (friction and armature act on
/// τ only), every field filled (joint-frame axes, see [`NewtonEulerLinks`]).
///
/// ```
/// use jointspace::{model::zoo, dynamics::{link_dynamics, DynamicsOptions, DynamicsWorkspace}};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let mut ws = DynamicsWorkspace::new(&arm);
/// let links = link_dynamics(&arm, &mut ws, &[0.0, 0.0], &[1.0, 0.0], &[0.0, 0.0], &DynamicsOptions::default())
///     .unwrap();
/// assert!((links.omega[1].z - 1.0).abs() < 1e-15); // ω₂ = θ̇₁ ẑ
/// ```
pub fn link_dynamics<'w>(
    model: &Model,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    options: &DynamicsOptions,
) -> Result<&'w NewtonEulerLinks> {
    let options = DynamicsOptions {
        friction: false,
        armature: false,
        ..*options
    };
    inverse_dynamics(model, ws, q, qd, qdd, &options)?;
    Ok(&ws.links)
}

/// The torques that hold the arm still at `q` while the tool exerts `wrench` = [f; n] (N, N·m;
/// about the tool origin, tool-frame axes) on the environment, against `gravity` (world frame,
/// m/s²; `None` for the model's): τ = Jᵀ F + G(q) (Craig §5.9 with gravity, §6.5 with
/// q̇ = q̈ = 0).
///
/// ```
/// use jointspace::{model::zoo, dynamics::{static_torques, DynamicsWorkspace}};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let mut ws = DynamicsWorkspace::new(&arm);
/// let tau = static_torques(&arm, &mut ws, &[0.0, 0.0], &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0], None).unwrap();
/// assert!((tau[0] - 2.0).abs() < 1e-12); // gravity is along the joint axes here
/// ```
pub fn static_torques<'w>(
    model: &Model,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    wrench: &[f64],
    gravity: Option<Vector3<f64>>,
) -> Result<&'w DVector<f64>> {
    ws.check_model(model)?;
    model.check_q("q", q)?;
    check_vector("wrench", wrench, 6)?;
    let options = DynamicsOptions {
        gravity,
        wrench: Some(nalgebra::Vector6::from_column_slice(wrench)),
        ..DynamicsOptions::default()
    };
    options.check()?;
    local_transforms(model, &mut ws.data.joint_local, q);
    newton_euler(
        model,
        &ws.data.joint_local,
        &mut ws.links,
        None,
        None,
        &options.base_gravity(model),
        options.tool_wrench().as_ref(),
        ws.tau.as_mut_slice(),
    );
    Ok(&ws.tau)
}

/// ᵖXᵢ(q) for every joint into `joint_local` (no world poses: dynamics needs only these).
#[inline]
pub(crate) fn local_transforms(model: &Model, joint_local: &mut [Pose], q: &[f64]) {
    for ((x, joint), &qi) in joint_local.iter_mut().zip(model.joints()).zip(q) {
        *x = placed_motion(&joint.placement, joint.kind, qi);
    }
}

/// τ += η² I_m q̈ (armature) and τ += F(q̇) (friction), as `options` asks.
#[inline]
pub(crate) fn add_drive_terms(
    model: &Model,
    tau: &mut DVector<f64>,
    qd: &[f64],
    qdd: Option<&[f64]>,
    options: &DynamicsOptions,
) {
    for (i, joint) in model.joints().iter().enumerate() {
        if let (true, Some(qdd)) = (options.armature, qdd) {
            tau[i] += joint.drive.reflected_inertia() * qdd[i];
        }
        if options.friction {
            tau[i] += joint.drive.friction(qd[i]);
        }
    }
}

/// The two Newton–Euler passes on the joint transforms `x` (ᵖXᵢ): rigid-body torques into
/// `tau`, per-link quantities into `links`. `qd`/`qdd` of `None` mean zero; `g` is gravity in
/// the base frame; `wrench` the tool wrench (tool frame).
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn newton_euler(
    model: &Model,
    x: &[Pose],
    links: &mut NewtonEulerLinks,
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    g: &Vector3<f64>,
    wrench: Option<&Force>,
    tau: &mut [f64],
) {
    let z = Vector3::z();
    for (i, joint) in model.joints().iter().enumerate() {
        let r = x[i].rotation.matrix();
        let p = &x[i].translation.vector;
        let (w_p, wd_p, a_p) = match joint.parent {
            Some(k) => (links.omega[k], links.omega_dot[k], links.acceleration[k]),
            None => (Vector3::zeros(), Vector3::zeros(), -g), // ⁰ω = ⁰ω̇ = 0, ⁰v̇ = −g
        };
        // ᵖω̇ × ᵖP + ᵖω × (ᵖω × ᵖP) + ᵖv̇: the parent's acceleration at the origin of frame i
        let a_origin = wd_p.cross(p) + w_p.cross(&w_p.cross(p)) + a_p;
        let w_in = r.tr_mul(&w_p); // ⁱR_p ᵖω
        let mut wd = r.tr_mul(&wd_p); // ⁱR_p ᵖω̇
        let mut a = r.tr_mul(&a_origin); // ⁱv̇ = ⁱR_p (…)  (6.47)
        let qdi = qd.map_or(0.0, |v| v[i]);
        let qddi = qdd.map_or(0.0, |v| v[i]);
        let w = match joint.kind {
            JointKind::Revolute => {
                // ⁱω̇ = ⁱR_p ᵖω̇ + ⁱR_p ᵖω × θ̇ ẑ + θ̈ ẑ  (6.46), the cross product written out
                wd += Vector3::new(w_in.y * qdi, -w_in.x * qdi, qddi);
                w_in + z * qdi // ⁱω = ⁱR_p ᵖω + θ̇ ẑ  (6.45)
            }
            JointKind::Prismatic => {
                // ⁱv̇ += 2 ⁱω × ḋ ẑ + d̈ ẑ  (6.47 for a sliding joint), the cross product written out
                a += Vector3::new(2.0 * w_in.y * qdi, -2.0 * w_in.x * qdi, qddi);
                w_in
            }
        };
        let body = &model.inertials()[i];
        let c = &body.com;
        let a_c = wd.cross(c) + w.cross(&w.cross(c)) + a; // ⁱv̇_C  (6.48)
        let f_inertial = a_c * body.mass; // F = m v̇_C  (6.49)
        let n_inertial = body.inertia * wd + w.cross(&(body.inertia * w)); // N = ᶜI ω̇ + ω × ᶜI ω  (6.50)
        links.omega[i] = w;
        links.omega_dot[i] = wd;
        links.acceleration[i] = a;
        links.com_acceleration[i] = a_c;
        links.inertial_force[i] = f_inertial;
        links.inertial_moment[i] = n_inertial;
        links.force[i] = f_inertial; // fᵢ = Fᵢ + Σ children  (6.51)
        links.moment[i] = n_inertial + c.cross(&f_inertial); // nᵢ = Nᵢ + P_C × Fᵢ + Σ children  (6.52)
    }
    if let Some(w) = wrench {
        // f_{n+1}, n_{n+1} moved from the tool frame into the tip joint frame: ᵗⁱᵖX_tool* w.
        let w = model.tip_from_joint().act(w);
        links.force[model.tip()] += w.linear;
        links.moment[model.tip()] += w.angular;
    }
    inward_pass(model, x, links, tau);
}

/// The inward Newton–Euler pass: from each link's own fᵢ = Fᵢ, nᵢ = Nᵢ + P_C × Fᵢ in `links`,
/// adds the children, ᵖ[f; n] += ᵖXᵢ* ⁱ[f; n] (ᵖf += ᵖRᵢ ⁱf, ᵖn += ᵖRᵢ ⁱn + ᵖPᵢ × ᵖRᵢ ⁱf,
/// Craig eq. 6.51–6.52), and projects on the joint axes: τᵢ = nᵢᵀẑ (revolute) or fᵢᵀẑ
/// (prismatic) (eq. 6.53).
#[inline]
pub(crate) fn inward_pass(model: &Model, x: &[Pose], links: &mut NewtonEulerLinks, tau: &mut [f64]) {
    for i in (0..model.dof()).rev() {
        let joint = &model.joints()[i];
        let f = Force::new(links.force[i], links.moment[i]);
        tau[i] = along_axis(joint.kind, &f); // τᵢ = Sᵢᵀ [fᵢ; nᵢ]  (6.53)
        if let Some(k) = joint.parent {
            let f_p = x[i].act(&f); // ᵖXᵢ* [fᵢ; nᵢ]
            links.force[k] += f_p.linear;
            links.moment[k] += f_p.angular;
        }
    }
}
