//! Forward dynamics q̈ = M⁻¹(τ − V − G − F): by the articulated-body algorithm (Featherstone,
//! *Rigid Body Dynamics Algorithms*, 2008, Table 7.1, here in world coordinates as Pinocchio
//! does; see the frame note in [`crate::dynamics`]) or by Cholesky of M.

use nalgebra::{DVector, Matrix3, Vector3};

use super::crba::{crba, factor_mass_matrix, solve_factored};
use super::rnea::{local_transforms, newton_euler};
use super::{DynamicsOptions, DynamicsWorkspace};
use crate::error::{Error, Result};
use crate::kinematics::forward::forward_kinematics_unchecked;
use crate::model::{JointKind, Model};
use crate::spatial::{Act, Force, Motion, Pose};
#[cfg(test)]
use crate::spatial::{ArticulatedInertia, SpatialInertia};

/// How [`forward_dynamics`] solves for q̈.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ForwardMethod {
    /// The articulated-body algorithm, O(n) (the default).
    #[default]
    Aba,
    /// M from the composite-rigid-body algorithm, V + G from Newton–Euler, then a Cholesky
    /// solve, O(n³).
    Cholesky,
}

impl ForwardMethod {
    /// Parses `"aba"` or `"cholesky"`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "aba" => Ok(ForwardMethod::Aba),
            "cholesky" => Ok(ForwardMethod::Cholesky),
            _ => Err(Error::unknown_name(
                "forward-dynamics method",
                s,
                ["aba", "cholesky"],
            )),
        }
    }
}

/// The articulated-body algorithm's per-joint quantities, world frame (about the world origin,
/// world axes), each of length n.
#[derive(Debug, Clone)]
pub(crate) struct AbaBuffers {
    /// Sᵢ: joint i's motion subspace (unit twist).
    axis: Vec<Motion>,
    /// vᵢ: link i's spatial velocity.
    velocity: Vec<Motion>,
    /// cᵢ = vᵢ × Sᵢ q̇ᵢ: the velocity-product acceleration.
    bias_acceleration: Vec<Motion>,
    /// Iᴬᵢ: articulated-body inertia of the subtree at joint i.
    articulated: Vec<Abi>,
    /// pᴬᵢ: articulated bias force.
    bias_force: Vec<Force>,
    /// Uᵢ = Iᴬᵢ Sᵢ.
    u_force: Vec<Force>,
    /// 1/Dᵢ = 1/(SᵢᵀUᵢ).
    d_inv: Vec<f64>,
    /// uᵢ = τᵢ − Sᵢᵀ pᴬᵢ.
    u: Vec<f64>,
    /// aᵢ: link i's spatial acceleration.
    acceleration: Vec<Motion>,
}

impl AbaBuffers {
    /// Zeros for n joints.
    pub(crate) fn new(n: usize) -> AbaBuffers {
        AbaBuffers {
            axis: vec![Motion::ZERO; n],
            velocity: vec![Motion::ZERO; n],
            bias_acceleration: vec![Motion::ZERO; n],
            articulated: vec![Abi::ZERO; n],
            bias_force: vec![Force::ZERO; n],
            u_force: vec![Force::ZERO; n],
            d_inv: vec![0.0; n],
            u: vec![0.0; n],
            acceleration: vec![Motion::ZERO; n],
        }
    }
}

/// Joint accelerations q̈ (rad/s² or m/s², length n) under torques `tau` at (`q`, `qd`):
/// q̈ = M⁻¹(τ − V − G − F − Jᵀw) with what `options` includes (gravity, the tool wrench w the
/// tool exerts, friction F, armature η² I_m on M's diagonal) — the inverse of
/// [`super::inverse_dynamics`] with the same options. Errors with [`Error::Singular`] if a
/// joint moves nothing with mass.
///
/// ```
/// use jointspace::{model::zoo, dynamics::*};
/// let puma = zoo::puma560().unwrap();
/// let mut ws = DynamicsWorkspace::new(&puma);
/// let (q, qd) = ([0.1, -0.5, 0.3, 0.2, 0.6, -0.1], [0.3, 0.2, -0.1, 0.4, -0.2, 0.5]);
/// let qdd = [1.0, -0.5, 0.2, 0.3, 0.1, -0.4];
/// let tau = rnea(&puma, &mut ws, &q, &qd, &qdd).unwrap().clone();
/// let options = DynamicsOptions::default();
/// let back = forward_dynamics(&puma, &mut ws, &q, &qd, tau.as_slice(), ForwardMethod::Aba, &options).unwrap();
/// assert!(back.iter().zip(qdd).all(|(a, b)| (a - b).abs() < 1e-9));
/// ```
pub fn forward_dynamics<'w>(
    model: &Model,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    method: ForwardMethod,
    options: &DynamicsOptions,
) -> Result<&'w DVector<f64>> {
    ws.check_model(model)?;
    model.check_q("q", q)?;
    model.check_q("qd", qd)?;
    forward_dynamics_checked_state(model, ws, q, qd, tau, method, options)
}

/// [`forward_dynamics`] for a state the caller has checked: `ws` made for `model`, `q` and
/// `qd` of length n and finite (the simulator checks them at every stage, [`crate::sim`]).
/// τ and the options are still checked, with the same errors. Inlined into
/// [`forward_dynamics`], which adds the skipped checks in front.
///
/// Gain: a simulated RK4 step of computed-torque control on the Panda 47,277 → 46,581
/// instructions (−1.5 %, callgrind); a [`forward_dynamics`] call unchanged (8,729).
#[inline(always)]
pub(crate) fn forward_dynamics_checked_state<'w>(
    model: &Model,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    method: ForwardMethod,
    options: &DynamicsOptions,
) -> Result<&'w DVector<f64>> {
    debug_assert!(ws.check_model(model).is_ok() && q.len() == model.dof() && qd.len() == model.dof());
    model.check_q("tau", tau)?;
    options.check()?;
    // τ' = τ − F(q̇)
    for (i, joint) in model.joints().iter().enumerate() {
        ws.ddq[i] = tau[i]
            - if options.friction {
                joint.drive.friction(qd[i])
            } else {
                0.0
            };
    }
    match method {
        ForwardMethod::Aba => {
            forward_kinematics_unchecked(model, &mut ws.data, q);
            let g = options.gravity.unwrap_or(*model.gravity()); // world frame
            let wrench = options.tool_wrench().map(|w| ws.data.tool_pose.act(&w)); // about the world origin
            aba(
                model,
                &ws.data.joint_world,
                &mut ws.aba,
                ws.ddq.as_mut_slice(),
                qd,
                &g,
                wrench.as_ref(),
                options.armature,
            )?;
        }
        ForwardMethod::Cholesky => {
            local_transforms(model, &mut ws.data.joint_local, q);
            let x = &ws.data.joint_local;
            crba(model, x, &mut ws.composite, &mut ws.mass_matrix, options.armature);
            factor_mass_matrix(model, &ws.mass_matrix, &mut ws.cholesky)?;
            // bias b = V + G + Jᵀw: Newton–Euler with q̈ = 0
            newton_euler(
                model,
                x,
                &mut ws.links,
                Some(qd),
                None,
                &options.base_gravity(model),
                options.tool_wrench().as_ref(),
                ws.tau.as_mut_slice(),
            );
            ws.ddq -= &ws.tau; // τ' − b
            solve_factored(&ws.cholesky, ws.ddq.as_mut_slice()); // q̈ = M⁻¹ (τ' − b)
        }
    }
    Ok(&ws.ddq)
}

/// A symmetric 3×3 matrix kept as its six unique entries.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sym3 {
    xx: f64,
    yy: f64,
    zz: f64,
    xy: f64,
    xz: f64,
    yz: f64,
}

impl Sym3 {
    const ZERO: Sym3 = Sym3 {
        xx: 0.0,
        yy: 0.0,
        zz: 0.0,
        xy: 0.0,
        xz: 0.0,
        yz: 0.0,
    };

    /// S v.
    #[inline(always)]
    fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.xx * v.x + self.xy * v.y + self.xz * v.z,
            self.xy * v.x + self.yy * v.y + self.yz * v.z,
            self.xz * v.x + self.yz * v.y + self.zz * v.z,
        )
    }

    /// S − k uᵀ for S − U D⁻¹ Uᵀ's symmetric blocks (k = u D⁻¹, so k uᵀ is symmetric).
    #[inline(always)]
    fn minus_outer(&self, k: &Vector3<f64>, u: &Vector3<f64>) -> Sym3 {
        Sym3 {
            xx: self.xx - k.x * u.x,
            yy: self.yy - k.y * u.y,
            zz: self.zz - k.z * u.z,
            xy: self.xy - k.x * u.y,
            xz: self.xz - k.x * u.z,
            yz: self.yz - k.y * u.z,
        }
    }

    #[inline(always)]
    fn add_assign(&mut self, o: &Sym3) {
        self.xx += o.xx;
        self.yy += o.yy;
        self.zz += o.zz;
        self.xy += o.xy;
        self.xz += o.xz;
        self.yz += o.yz;
    }
}

/// An articulated-body inertia `[[A, B], [Bᵀ, C]]` (Featherstone §7.2, linear part first) on
/// its 21 unique entries: A and C symmetric, B general.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Abi {
    a: Sym3,
    b: Matrix3<f64>,
    c: Sym3,
}

impl Abi {
    const ZERO: Abi = Abi {
        a: Sym3::ZERO,
        b: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        c: Sym3::ZERO,
    };

    /// I [v; ω] = [A v + B ω; Bᵀ v + C ω].
    #[inline(always)]
    fn mul(&self, m: &Motion) -> Force {
        Force::new(
            self.a.mul(&m.linear) + self.b * m.angular,
            self.b.tr_mul(&m.linear) + self.c.mul(&m.angular),
        )
    }

    /// I [v; 0] = [A v; Bᵀ v] (a prismatic joint's S).
    #[inline(always)]
    fn mul_linear(&self, v: &Vector3<f64>) -> Force {
        Force::new(self.a.mul(v), self.b.tr_mul(v))
    }

    /// I − U D⁻¹ Uᵀ with `k` = U D⁻¹ (Featherstone eq. 7.37).
    #[inline(always)]
    fn minus_outer(&self, k: &Force, u: &Force) -> Abi {
        Abi {
            a: self.a.minus_outer(&k.linear, &u.linear),
            b: self.b - k.linear * u.angular.transpose(),
            c: self.c.minus_outer(&k.angular, &u.angular),
        }
    }

    #[inline(always)]
    fn add_assign(&mut self, o: &Abi) {
        self.a.add_assign(&o.a);
        self.b += o.b;
        self.c.add_assign(&o.c);
    }
}

/// The ABA passes in the world frame (every spatial quantity about the world origin in world
/// axes, so an articulated inertia passes to the parent by a plain sum), reading τ' from `ddq`
/// and writing q̈ there. `joint_world`: ʷXᵢ (FK); `g`: gravity, world frame; `wrench`: the
/// tool's wrench about the world origin.
///
/// The same equations as the plain reference [`aba_reference`] (Featherstone Table 7.1), tuned:
/// - Iᴬ on its 21 unique entries ([`Abi`]: A, C symmetric), so Iᴬ − UUᵀ/D and the sum into
///   the parent touch 21 numbers, not 27;
/// - the rigid inertia in world coordinates straight from the body's parameters, symmetric:
///   c = ʷRᵢ cᵢ + ʷpᵢ, ᶜI = R ᶜIᵢ Rᵀ (upper triangle), I_o = ᶜI + m (cᵀc 1 − c cᵀ), h = m c,
///   and Iᴬᵢ starts as [[m 1, −[h]×], [[h]×, I_o]] (Featherstone eq. 2.63, halves swapped);
/// - pᴬᵢ = vᵢ ×* Iᵢvᵢ with Iᵢvᵢ = [m v − h × ω; I_o ω + h × v] (10 parameters, not 6×6);
/// - a prismatic joint's U = Iᴬ[ẑ; 0] skips the angular half; the root's c = S q̇ × S q̇ = 0;
/// - Iᴬᵢ read in place in pass 2 (a copy of its entries cost ≈ 4 %).
///
/// Gain (callgrind instructions per [`forward_dynamics`] call, default options): Panda 9,959 →
/// 8,729 (−12 %), Puma 560 8,534 → 7,481 (−12 %).
#[allow(clippy::too_many_arguments)]
fn aba(
    model: &Model,
    joint_world: &[Pose],
    b: &mut AbaBuffers,
    ddq: &mut [f64],
    qd: &[f64],
    g: &Vector3<f64>,
    wrench: Option<&Force>,
    armature: bool,
) -> Result<()> {
    let n = model.dof();
    let joints = &model.joints()[..n];
    let inertials = &model.inertials()[..n];
    let joint_world = &joint_world[..n];
    let qd = &qd[..n];
    let ddq = &mut ddq[..n];
    // Pass 1, outward (Table 7.1): Sᵢ, vᵢ, cᵢ, Iᴬᵢ = Iᵢ and pᴬᵢ = vᵢ ×* Iᵢ vᵢ.
    for i in 0..n {
        let joint = &joints[i];
        let xw = &joint_world[i];
        let r = xw.rotation.matrix();
        let p = &xw.translation.vector;
        let z: Vector3<f64> = r.column(2).into();
        let s = match joint.kind {
            JointKind::Revolute => Motion::new(p.cross(&z), z), // ʷXᵢ [0; ẑ] = [o × ẑ; ẑ]
            JointKind::Prismatic => Motion::new(z, Vector3::zeros()), // ʷXᵢ [ẑ; 0] = [ẑ; 0]
        };
        let v_joint = s * qd[i];
        let v = match joint.parent {
            Some(k) => b.velocity[k] + v_joint, // vᵢ = vₚ + Sᵢ q̇ᵢ
            None => v_joint,
        };
        // Iᵢ in world coordinates from the body's parameters.
        let body = &inertials[i];
        let m = body.mass;
        let c = r * body.com + p; // world centre of mass
        let ri = r * body.inertia; // R ᶜI
        let row = |k: usize| Vector3::new(r[(k, 0)], r[(k, 1)], r[(k, 2)]);
        let (r0, r1, r2) = (row(0), row(1), row(2));
        let ri0 = Vector3::new(ri[(0, 0)], ri[(0, 1)], ri[(0, 2)]);
        let ri1 = Vector3::new(ri[(1, 0)], ri[(1, 1)], ri[(1, 2)]);
        let ri2 = Vector3::new(ri[(2, 0)], ri[(2, 1)], ri[(2, 2)]);
        let h = c * m; // h = m c
        // I_o = R ᶜI Rᵀ + m (cᵀc 1 − c cᵀ), upper triangle
        let io = Sym3 {
            xx: ri0.dot(&r0) + (h.y * c.y + h.z * c.z),
            yy: ri1.dot(&r1) + (h.x * c.x + h.z * c.z),
            zz: ri2.dot(&r2) + (h.x * c.x + h.y * c.y),
            xy: ri0.dot(&r1) - h.x * c.y,
            xz: ri0.dot(&r2) - h.x * c.z,
            yz: ri1.dot(&r2) - h.y * c.z,
        };
        // Iᵢ vᵢ = [m v − h × ω; I_o ω + h × v]
        let momentum = Force::new(
            v.linear * m - h.cross(&v.angular),
            io.mul(&v.angular) + h.cross(&v.linear),
        );
        b.bias_acceleration[i] = match joint.parent {
            Some(_) => v.cross(&v_joint), // cᵢ = vᵢ × Sᵢ q̇ᵢ
            None => Motion::ZERO,         // S q̇ × S q̇ = 0
        };
        b.bias_force[i] = v.cross_force(&momentum); // pᴬᵢ = vᵢ ×* Iᵢ vᵢ
        // Iᴬᵢ = Iᵢ = [[m 1, −[h]×], [[h]×, I_o]]
        b.articulated[i] = Abi {
            a: Sym3 {
                xx: m,
                yy: m,
                zz: m,
                xy: 0.0,
                xz: 0.0,
                yz: 0.0,
            },
            b: Matrix3::new(0.0, h.z, -h.y, -h.z, 0.0, h.x, h.y, -h.x, 0.0),
            c: io,
        };
        b.velocity[i] = v;
        b.axis[i] = s;
    }
    if let Some(w) = wrench {
        b.bias_force[model.tip()] += *w; // the environment pushes on the tool with −w
    }
    // Pass 2, inward: Uᵢ = Iᴬᵢ Sᵢ, Dᵢ = SᵢᵀUᵢ, uᵢ = τᵢ − Sᵢᵀpᴬᵢ; the parent receives
    // Iᵃ = Iᴬ − UUᵀ/D and pᵃ = pᴬ + Iᵃc + U u/D.
    for i in (0..n).rev() {
        let joint = &joints[i];
        let s = b.axis[i];
        let (before, rest) = b.articulated.split_at_mut(i);
        let ia = &rest[0];
        let u_force = match joint.kind {
            JointKind::Revolute => ia.mul(&s), // Uᵢ = Iᴬᵢ Sᵢ
            JointKind::Prismatic => ia.mul_linear(&s.linear),
        };
        let d = s.dot(&u_force) // Dᵢ = SᵢᵀUᵢ (+ η² I_m)
            + if armature {
                joint.drive.reflected_inertia()
            } else {
                0.0
            };
        if !(d > 0.0 && d.is_finite()) {
            return Err(singular(model, i, d));
        }
        let d_inv = 1.0 / d;
        let pa_i = b.bias_force[i];
        let u = ddq[i] - s.dot(&pa_i); // uᵢ = τᵢ − Sᵢᵀpᴬᵢ
        b.u_force[i] = u_force;
        b.d_inv[i] = d_inv;
        b.u[i] = u;
        if let Some(k) = joint.parent {
            let ia_reduced = ia.minus_outer(&(u_force * d_inv), &u_force); // Iᵃ = Iᴬ − U D⁻¹ Uᵀ
            let pa = pa_i + ia_reduced.mul(&b.bias_acceleration[i]) + u_force * (u * d_inv); // pᵃ = pᴬ + Iᵃc + U D⁻¹ u
            before[k].add_assign(&ia_reduced);
            b.bias_force[k] += pa;
        }
    }
    // Pass 3, outward: a′ᵢ = aₚ + cᵢ, q̈ᵢ = (uᵢ − Uᵢᵀa′ᵢ)/Dᵢ, aᵢ = a′ᵢ + Sᵢq̈ᵢ, from a₀ = [−g; 0].
    let base_acceleration = Motion::new(-g, Vector3::zeros());
    for (i, (joint, qdd)) in joints.iter().zip(ddq.iter_mut()).enumerate() {
        let a_parent = match joint.parent {
            Some(k) => b.acceleration[k],
            None => base_acceleration,
        };
        let a = a_parent + b.bias_acceleration[i]; // a′ᵢ = aₚ + cᵢ
        *qdd = (b.u[i] - b.u_force[i].dot(&a)) * b.d_inv[i]; // q̈ᵢ = (uᵢ − Uᵢᵀa′ᵢ)/Dᵢ
        b.acceleration[i] = a + b.axis[i] * *qdd; // aᵢ = a′ᵢ + Sᵢ q̈ᵢ
    }
    Ok(())
}

/// The error of a joint whose articulated inertia about its axis, `d`, is not positive.
#[cold]
fn singular(model: &Model, i: usize, d: f64) -> Error {
    Error::Singular {
        reason: format!(
            "{} moves no mass or inertia about its axis (articulated inertia {d:.3e}), so its acceleration is undefined",
            super::joint_label(model, i)
        ),
    }
}

#[cfg(test)]
/// [`aba_reference`]'s buffers: [`AbaBuffers`] with Iᴬ as three full 3×3 blocks.
#[derive(Debug, Clone)]
struct ReferenceBuffers {
    /// Sᵢ: joint i's motion subspace (unit twist).
    axis: Vec<Motion>,
    /// vᵢ: link i's spatial velocity.
    velocity: Vec<Motion>,
    /// cᵢ = vᵢ × Sᵢ q̇ᵢ: the velocity-product acceleration.
    bias_acceleration: Vec<Motion>,
    /// Iᴬᵢ: articulated-body inertia of the subtree at joint i.
    articulated: Vec<ArticulatedInertia>,
    /// pᴬᵢ: articulated bias force.
    bias_force: Vec<Force>,
    /// Uᵢ = Iᴬᵢ Sᵢ.
    u_force: Vec<Force>,
    /// 1/Dᵢ = 1/(SᵢᵀUᵢ).
    d_inv: Vec<f64>,
    /// uᵢ = τᵢ − Sᵢᵀ pᴬᵢ.
    u: Vec<f64>,
    /// aᵢ: link i's spatial acceleration.
    acceleration: Vec<Motion>,
}

#[cfg(test)]
impl ReferenceBuffers {
    /// Zeros for n joints.
    fn new(n: usize) -> ReferenceBuffers {
        ReferenceBuffers {
            axis: vec![Motion::ZERO; n],
            velocity: vec![Motion::ZERO; n],
            bias_acceleration: vec![Motion::ZERO; n],
            articulated: vec![ArticulatedInertia::ZERO; n],
            bias_force: vec![Force::ZERO; n],
            u_force: vec![Force::ZERO; n],
            d_inv: vec![0.0; n],
            u: vec![0.0; n],
            acceleration: vec![Motion::ZERO; n],
        }
    }
}

#[cfg(test)]
/// The plain reference for [`aba`] (the textbook passes on [`ArticulatedInertia`] and
/// [`SpatialInertia`]): the ABA passes in the world frame (every spatial quantity about the world origin in world
/// axes, so an articulated inertia passes to the parent by a plain sum), reading τ' from `ddq`
/// and writing q̈ there. `joint_world`: ʷXᵢ (FK); `g`: gravity, world frame; `wrench`: the
/// tool's wrench about the world origin.
#[allow(clippy::too_many_arguments)]
fn aba_reference(
    model: &Model,
    joint_world: &[Pose],
    b: &mut ReferenceBuffers,
    ddq: &mut [f64],
    qd: &[f64],
    g: &Vector3<f64>,
    wrench: Option<&Force>,
    armature: bool,
) -> Result<()> {
    let n = model.dof();
    // Pass 1, outward (Table 7.1): Sᵢ, vᵢ, cᵢ, Iᴬᵢ = Iᵢ and pᴬᵢ = vᵢ ×* Iᵢ vᵢ.
    for i in 0..n {
        let joint = &model.joints()[i];
        let xw = &joint_world[i];
        let z: Vector3<f64> = xw.rotation.matrix().column(2).into();
        let s = match joint.kind {
            JointKind::Revolute => Motion::new(xw.translation.vector.cross(&z), z), // ʷXᵢ [0; ẑ] = [o × ẑ; ẑ]
            JointKind::Prismatic => Motion::new(z, Vector3::zeros()),               // ʷXᵢ [ẑ; 0] = [ẑ; 0]
        };
        let v_joint = s * qd[i];
        let v = match joint.parent {
            Some(k) => b.velocity[k] + v_joint, // vᵢ = vₚ + Sᵢ q̇ᵢ
            None => v_joint,
        };
        // Iᵢ in world coordinates, ʷXᵢ* Iᵢ ⁱX_w, computed as the body described in the world
        // (R ᶜI Rᵀ about the world centre of mass, one parallel-axis shift): the whole ABA
        // runs ≈ 10 % faster than with the general transport `xw.act(&Iᵢ)`.
        let inertia = SpatialInertia::from_inertial(&model.inertials()[i].expressed_in(xw));
        b.bias_acceleration[i] = v.cross(&v_joint); // cᵢ = vᵢ × Sᵢ q̇ᵢ
        b.bias_force[i] = v.cross_force(&(inertia * v)); // pᴬᵢ = vᵢ ×* Iᵢ vᵢ
        b.articulated[i] = inertia.into();
        b.velocity[i] = v;
        b.axis[i] = s;
    }
    if let Some(w) = wrench {
        b.bias_force[model.tip()] += *w; // the environment pushes on the tool with −w
    }
    // Pass 2, inward: Uᵢ = Iᴬᵢ Sᵢ, Dᵢ = SᵢᵀUᵢ, uᵢ = τᵢ − Sᵢᵀpᴬᵢ; the parent receives
    // Iᵃ = Iᴬ − UUᵀ/D and pᵃ = pᴬ + Iᵃc + U u/D.
    for i in (0..n).rev() {
        let joint = &model.joints()[i];
        let s = b.axis[i];
        let ia = b.articulated[i];
        let u_force = ia * s; // Uᵢ = Iᴬᵢ Sᵢ
        let d = s.dot(&u_force) // Dᵢ = SᵢᵀUᵢ (+ η² I_m)
            + if armature {
                joint.drive.reflected_inertia()
            } else {
                0.0
            };
        if !(d > 0.0 && d.is_finite()) {
            return Err(Error::Singular {
                reason: format!(
                    "{} moves no mass or inertia about its axis (articulated inertia {d:.3e}), so its acceleration is undefined",
                    super::joint_label(model, i)
                ),
            });
        }
        let d_inv = 1.0 / d;
        let u = ddq[i] - s.dot(&b.bias_force[i]); // uᵢ = τᵢ − Sᵢᵀpᴬᵢ
        b.u_force[i] = u_force;
        b.d_inv[i] = d_inv;
        b.u[i] = u;
        if let Some(k) = joint.parent {
            let ia_reduced = ia.minus_outer(&u_force, d_inv); // Iᵃ = Iᴬ − U D⁻¹ Uᵀ
            let pa = b.bias_force[i] + ia_reduced * b.bias_acceleration[i] + u_force * (u * d_inv); // pᵃ = pᴬ + Iᵃc + U D⁻¹ u
            b.articulated[k] += ia_reduced;
            b.bias_force[k] += pa;
        }
    }
    // Pass 3, outward: a′ᵢ = aₚ + cᵢ, q̈ᵢ = (uᵢ − Uᵢᵀa′ᵢ)/Dᵢ, aᵢ = a′ᵢ + Sᵢq̈ᵢ, from a₀ = [−g; 0].
    let base_acceleration = Motion::new(-g, Vector3::zeros());
    for (i, (joint, qdd)) in model.joints().iter().zip(ddq.iter_mut()).enumerate() {
        let a_parent = match joint.parent {
            Some(k) => b.acceleration[k],
            None => base_acceleration,
        };
        let a = a_parent + b.bias_acceleration[i]; // a′ᵢ = aₚ + cᵢ
        *qdd = (b.u[i] - b.u_force[i].dot(&a)) * b.d_inv[i]; // q̈ᵢ = (uᵢ − Uᵢᵀa′ᵢ)/Dᵢ
        b.acceleration[i] = a + b.axis[i] * *qdd; // aᵢ = a′ᵢ + Sᵢ q̈ᵢ
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use nalgebra::{DVector, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6};

    use super::{ReferenceBuffers, aba_reference};
    use crate::dynamics::{DynamicsOptions, DynamicsWorkspace, ForwardMethod, forward_dynamics};
    use crate::kinematics::forward::forward_kinematics_unchecked;
    use crate::model::{Drive, Joint, JointKind, Limits, Model, ModelBuilder, zoo};
    use crate::spatial::{Act, Inertial, Pose};

    /// xorshift64 uniform in [lo, hi).
    struct Rng(u64);
    impl Rng {
        fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            lo + (hi - lo) * (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn vector(&mut self, n: usize, half: f64) -> Vec<f64> {
            (0..n).map(|_| self.uniform(-half, half)).collect()
        }
        fn vector3(&mut self, half: f64) -> Vector3<f64> {
            Vector3::new(
                self.uniform(-half, half),
                self.uniform(-half, half),
                self.uniform(-half, half),
            )
        }
        fn rotation(&mut self) -> Rotation3<f64> {
            let q = nalgebra::Quaternion::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            UnitQuaternion::from_quaternion(q).to_rotation_matrix()
        }
    }

    /// A random model: joint i's parent from `parents`, prismatic where `prismatic` says,
    /// random placements, box bodies and drives.
    fn random_model(rng: &mut Rng, parents: &[Option<usize>], prismatic: &[usize]) -> Model {
        let mut builder = ModelBuilder::new("random").base(Pose::from_parts(
            Translation3::from(rng.vector3(0.3)),
            rng.rotation(),
        ));
        for (i, &parent) in parents.iter().enumerate() {
            let joint = Joint {
                name: format!("j{i}"),
                kind: if prismatic.contains(&i) {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                parent,
                placement: Pose::from_parts(Translation3::from(rng.vector3(0.4)), rng.rotation()),
                link_frame: Pose::identity(),
                limits: Limits::default(),
                drive: Drive {
                    viscous: rng.uniform(0.0, 0.5),
                    rotor_inertia: rng.uniform(0.0, 1e-3),
                    gear_ratio: rng.uniform(-50.0, 50.0),
                    ..Drive::default()
                },
            };
            let body = Inertial::solid_box(
                rng.uniform(0.5, 5.0),
                rng.uniform(0.05, 0.4),
                rng.uniform(0.05, 0.4),
                rng.uniform(0.05, 0.4),
            )
            .rotated(rng.rotation().matrix())
            .translated(rng.vector3(0.2));
            builder = builder.joint(joint, body);
        }
        builder.build().unwrap()
    }

    /// [`forward_dynamics`] with [`ForwardMethod::Aba`] through [`aba_reference`].
    fn forward_reference(
        model: &Model,
        ws: &mut DynamicsWorkspace,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        options: &DynamicsOptions,
    ) -> DVector<f64> {
        let mut ddq = DVector::from_fn(model.dof(), |i, _| {
            tau[i]
                - if options.friction {
                    model.joints()[i].drive.friction(qd[i])
                } else {
                    0.0
                }
        });
        forward_kinematics_unchecked(model, &mut ws.data, q);
        let g = options.gravity.unwrap_or(*model.gravity());
        let wrench = options.tool_wrench().map(|w| ws.data.tool_pose.act(&w));
        let mut b = ReferenceBuffers::new(model.dof());
        aba_reference(
            model,
            &ws.data.joint_world,
            &mut b,
            ddq.as_mut_slice(),
            qd,
            &g,
            wrench.as_ref(),
            options.armature,
        )
        .unwrap();
        ddq
    }

    #[test]
    fn tuned_aba_agrees_with_the_reference() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut models = vec![zoo::panda().unwrap(), zoo::puma560().unwrap()];
        for _ in 0..4 {
            models.push(random_model(
                &mut rng,
                &[None, Some(0), Some(1), Some(2), Some(3), Some(4), Some(5)],
                &[],
            ));
            models.push(random_model(
                &mut rng,
                &[None, Some(0), Some(1), Some(2), Some(3)],
                &[1, 4],
            ));
            models.push(random_model(
                &mut rng,
                &[None, Some(0), Some(1), Some(1), Some(3), Some(0)],
                &[3],
            ));
            models.push(random_model(&mut rng, &[None], &[0]));
        }
        let mut worst: f64 = 0.0;
        for model in &models {
            let n = model.dof();
            let mut ws = DynamicsWorkspace::new(model);
            for _ in 0..10 {
                let (q, qd, tau) = (rng.vector(n, 2.0), rng.vector(n, 3.0), rng.vector(n, 20.0));
                let wrench = Vector6::from_column_slice(&rng.vector(6, 5.0));
                for options in [
                    DynamicsOptions::default(),
                    DynamicsOptions {
                        friction: true,
                        armature: true,
                        ..DynamicsOptions::default()
                    },
                    DynamicsOptions {
                        friction: true,
                        armature: false,
                        wrench: Some(wrench),
                        gravity: Some(rng.vector3(10.0)),
                    },
                    DynamicsOptions {
                        gravity: Some(Vector3::zeros()),
                        ..DynamicsOptions::default()
                    },
                ] {
                    let reference = forward_reference(model, &mut ws, &q, &qd, &tau, &options);
                    let tuned = forward_dynamics(model, &mut ws, &q, &qd, &tau, ForwardMethod::Aba, &options)
                        .unwrap();
                    let error = (tuned - &reference).abs().max() / reference.abs().max().max(1.0);
                    worst = worst.max(error);
                    assert!(error < 1e-12, "{}: relative difference {error:e}", model.name());
                }
            }
        }
        println!("worst relative difference {worst:e}");
    }
}
