//! Control-law cross-checks (Craig ch. 9–10): each law against something that is not the law
//! itself — the plant's forward dynamics (ABA) closing the loop, hand formulas, the course's
//! steady-state error e_ss = f_dist / kp, the statics of τ = Jᵀ F, the strictly Cartesian arm
//! (J = I, Craig's remark on Figs. 10.12/10.13), finite differences of the Jacobian, and the
//! closed-form Cartesian dynamics of the planar 2R arm.

mod common;
use common::{Rng, random_dh_arm, random_q, random_tree};

use jointspace::control::{
    CartesianComputedTorque, CartesianGains, ComputedTorque, Controller, InverseJacobian, JointGains, Pd,
    PdGravity, Pid, Reference, Sensed, TransposeJacobian,
};
use jointspace::dynamics::cartesian::cartesian_dynamics_masked;
use jointspace::dynamics::{
    DynamicsOptions, DynamicsWorkspace, ForwardMethod, cartesian_dynamics, forward_dynamics, gravity,
    inverse_dynamics, mass_matrix,
};
use jointspace::kinematics::{Difference, ReferenceFrame, forward_kinematics, jacobian, jacobian_numeric};
use jointspace::model::{DhConvention, Drive, Joint, JointKind, Limits, Model, ModelBuilder, zoo};
use jointspace::sim::integrator::Rk4;
use jointspace::spatial::{Inertial, Pose, rot_x, rot_y, rotation_from_rotation_vector};
use jointspace::statics::jacobian_transpose_torques;
use jointspace::{Data, Error};
use nalgebra::{DMatrix, DVector, Matrix2, Matrix6, Matrix6xX, Translation3, Vector2, Vector3, Vector6};
use std::f64::consts::FRAC_PI_2;

/// Friction and rotor inertia on, as the plant of a simulation runs them.
const PLANT: DynamicsOptions = DynamicsOptions {
    gravity: None,
    wrench: None,
    friction: true,
    armature: true,
};

/// A random DH arm of `n` joints with random drives (friction, rotors), on a random base.
fn random_arm(rng: &mut Rng, n: usize) -> Model {
    let convention = if rng.chance(0.5) {
        DhConvention::Standard
    } else {
        DhConvention::Modified
    };
    let (table, _) = random_dh_arm(rng, n, convention);
    table
        .builder("random")
        .unwrap()
        .base(rng.pose(0.3))
        .build()
        .unwrap()
}

/// The same random arm with the last link `factor` times heavier (mass and inertia): a payload.
fn with_payload(rng: &mut Rng, n: usize, factor: f64) -> (Model, Model) {
    let (mut table, _) = random_dh_arm(rng, n, DhConvention::Standard);
    let plant = table.to_model("plant").unwrap();
    let last = table.rows.last_mut().unwrap();
    last.inertial.mass *= factor;
    last.inertial.inertia *= factor;
    (plant, table.to_model("with payload").unwrap())
}

/// A random joint reference of length n (tool fields unused by the joint laws).
fn random_reference(rng: &mut Rng, model: &Model) -> Reference {
    let n = model.dof();
    Reference {
        q: DVector::from_vec(random_q(rng, model)),
        qd: DVector::from_vec(rng.vector(n, -1.0, 1.0)),
        qdd: DVector::from_vec(rng.vector(n, -2.0, 2.0)),
        ..Reference::at_rest(&vec![0.0; n], Pose::identity())
    }
}

/// Random gains: kp, kv, ki with kv·kp > ki (Hurwitz), limits large enough to be inactive.
fn random_gains(rng: &mut Rng, n: usize) -> JointGains {
    let kp = rng.vector(n, 10.0, 100.0);
    let kv = rng.vector(n, 2.0, 20.0);
    let ki: Vec<f64> = kp
        .iter()
        .zip(&kv)
        .map(|(p, v)| rng.uniform(0.0, 0.9) * p * v)
        .collect();
    JointGains::new(&kp, &kv)
        .unwrap()
        .with_integral(&ki, &vec![f64::INFINITY; n])
        .unwrap()
}

fn max_abs(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).abs().max()
}

/// τ′ = q̈_d + Kv ė + Kp e + Ki z by hand.
fn servo_by_hand(
    gains: &JointGains,
    reference: &Reference,
    q: &[f64],
    qd: &[f64],
    z: &[f64],
) -> DVector<f64> {
    DVector::from_fn(q.len(), |i, _| {
        reference.qdd[i]
            + gains.kv[i] * (reference.qd[i] - qd[i])
            + gains.kp[i] * (reference.q[i] - q[i])
            + gains.ki[i] * z[i]
    })
}

#[test]
fn computed_torque_with_the_exact_model_leaves_the_servo_acceleration() {
    // Craig Fig. 10.5 / eq. 10.11: with M̂ = M, ĥ = h the plant accelerates as q̈ = τ′, so the
    // error obeys ë + Kv ė + Kp e + Ki ∫e = 0. The plant is ABA with friction and rotors.
    let mut rng = Rng::new(1301);
    let mut arms = vec![
        zoo::puma560().unwrap(),
        zoo::stanford().unwrap(),
        random_tree(&mut rng),
    ];
    for n in [2, 3, 5, 7] {
        arms.push(random_arm(&mut rng, n));
    }
    for arm in arms {
        let n = arm.dof();
        let gains = random_gains(&mut rng, n);
        let mut ct = ComputedTorque::new(arm.clone(), gains.clone()).unwrap();
        ct.check(&arm).unwrap();
        assert_eq!(ct.state_len(), n);
        let mut plant = DynamicsWorkspace::new(&arm);
        for _ in 0..5 {
            let (q, qd) = (random_q(&mut rng, &arm), rng.vector(n, -1.5, 1.5));
            let z = rng.vector(n, -0.2, 0.2);
            let reference = random_reference(&mut rng, &arm);
            let (mut tau, mut zdot) = (vec![0.0; n], vec![0.0; n]);
            ct.torque(0.0, &Sensed::joints(&q, &qd), &reference, &z, &mut tau, &mut zdot)
                .unwrap();
            let qdd = forward_dynamics(&arm, &mut plant, &q, &qd, &tau, ForwardMethod::Aba, &PLANT).unwrap();
            let expected = servo_by_hand(&gains, &reference, &q, &qd, &z);
            assert!(
                max_abs(qdd, &expected) < 1e-8 * (1.0 + expected.amax()),
                "{}: {}",
                arm.name(),
                max_abs(qdd, &expected)
            );
            // ż = e (no limits active)
            let e = DVector::from_fn(n, |i, _| reference.q[i] - q[i]);
            assert!(max_abs(&DVector::from_vec(zdot), &e) < 1e-15);
        }
    }
}

#[test]
fn computed_torque_with_a_wrong_model_fails_by_the_predicted_amount() {
    // Craig eq. 10.13: with a model M̂, ĥ (here: a payload the controller believes in, or
    // does not know of) the plant accelerates as q̈ = τ′ + M⁻¹((M̂ − M) τ′ + ĥ − h), h = V + G + F.
    let mut rng = Rng::new(1302);
    for n in [3, 6] {
        let (plant_model, heavy) = with_payload(&mut rng, n, 1.8);
        for (plant, model) in [(&plant_model, &heavy), (&heavy, &plant_model)] {
            let gains = JointGains::critical(n, 8.0).unwrap();
            let mut ct = ComputedTorque::new(model.clone(), gains.clone()).unwrap();
            ct.check(plant).unwrap();
            let (mut ws, mut ws_hat) = (DynamicsWorkspace::new(plant), DynamicsWorkspace::new(model));
            for _ in 0..4 {
                let (q, qd) = (random_q(&mut rng, plant), rng.vector(n, -1.0, 1.0));
                let reference = random_reference(&mut rng, plant);
                let mut tau = vec![0.0; n];
                ct.torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut tau, &mut [])
                    .unwrap();
                let servo = servo_by_hand(&gains, &reference, &q, &qd, &[0.0; 8][..n]);
                assert!(max_abs(&DVector::from_column_slice(ct.servo_acceleration()), &servo) < 1e-12);
                let qdd = forward_dynamics(plant, &mut ws, &q, &qd, &tau, ForwardMethod::Aba, &PLANT)
                    .unwrap()
                    .clone();
                // The prediction from M (CRBA) and h (Newton–Euler at q̈ = 0) of both models.
                let m = mass_matrix(plant, &mut ws, &q, true).unwrap().clone();
                let m_hat = mass_matrix(model, &mut ws_hat, &q, true).unwrap().clone();
                let zero = vec![0.0; n];
                let h = inverse_dynamics(plant, &mut ws, &q, &qd, &zero, &PLANT)
                    .unwrap()
                    .clone();
                let h_hat = inverse_dynamics(model, &mut ws_hat, &q, &qd, &zero, &PLANT)
                    .unwrap()
                    .clone();
                let rhs = (&m_hat - &m) * &servo + h_hat - h;
                let predicted = m.cholesky().unwrap().solve(&rhs);
                let error = &qdd - &servo;
                assert!(
                    max_abs(&error, &predicted) < 1e-8 * (1.0 + predicted.amax()),
                    "{}",
                    max_abs(&error, &predicted)
                );
                assert!(error.amax() > 1e-3, "the mismatch must show: {}", error.amax());
            }
        }
    }
}

#[test]
fn pd_and_pid_follow_their_hand_formulas() {
    let mut rng = Rng::new(1303);
    for n in [1, 3, 6] {
        let model = random_arm(&mut rng, n);
        let gains = random_gains(&mut rng, n);
        let pd_gains = JointGains::new(gains.kp.as_slice(), gains.kv.as_slice()).unwrap();
        let mut pd = Pd::new(pd_gains.clone()).unwrap();
        let mut pid = Pid::new(gains.clone()).unwrap();
        pd.check(&model).unwrap();
        pid.check(&model).unwrap();
        assert_eq!((pd.state_len(), pid.state_len()), (0, n));
        for _ in 0..5 {
            let (q, qd, z) = (
                random_q(&mut rng, &model),
                rng.vector(n, -1.0, 1.0),
                rng.vector(n, -1.0, 1.0),
            );
            let reference = random_reference(&mut rng, &model);
            let mut tau = vec![0.0; n];
            pd.torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut tau, &mut [])
                .unwrap();
            for i in 0..n {
                let expected =
                    gains.kp[i] * (reference.q[i] - q[i]) + gains.kv[i] * (reference.qd[i] - qd[i]);
                assert!((tau[i] - expected).abs() < 1e-12 * (1.0 + expected.abs()));
            }
            let mut zdot = vec![0.0; n];
            pid.torque(0.0, &Sensed::joints(&q, &qd), &reference, &z, &mut tau, &mut zdot)
                .unwrap();
            for i in 0..n {
                let e = reference.q[i] - q[i];
                let expected = gains.kp[i] * e + gains.kv[i] * (reference.qd[i] - qd[i]) + gains.ki[i] * z[i];
                assert!((tau[i] - expected).abs() < 1e-12 * (1.0 + expected.abs()));
                assert_eq!(zdot[i], e);
            }
        }
    }
}

#[test]
fn pid_anti_windup_clamps_and_holds_the_integral() {
    let gains = JointGains::new(&[10.0, 10.0, 10.0, 10.0], &[0.0; 4])
        .unwrap()
        .with_integral(&[4.0; 4], &[0.5, 0.5, 0.5, 0.0])
        .unwrap();
    let mut pid = Pid::new(gains).unwrap();
    // e = q_d − q = (1, −1, 1, 1); z at, beyond, inside and at a zero limit.
    let reference = Reference::at_rest(&[1.0, -1.0, 0.0, 1.0], Pose::identity());
    let q = [0.0, 0.0, -1.0, 0.0];
    let z = [0.5, -0.9, -0.6, 0.0];
    let (mut tau, mut zdot) = ([0.0; 4], [0.0; 4]);
    pid.torque(
        0.0,
        &Sensed::joints(&q, &[0.0; 4]),
        &reference,
        &z,
        &mut tau,
        &mut zdot,
    )
    .unwrap();
    // joint 1: at +limit, e > 0 pushes outward → held; joint 2: beyond −limit, e < 0 → held,
    // and the law uses −0.5; joint 3: beyond −limit but e > 0 brings it back → integrates;
    // joint 4: limit 0 disables the integral.
    assert_eq!(zdot, [0.0, 0.0, 1.0, 0.0]);
    assert_eq!(tau, [10.0 + 2.0, -10.0 - 2.0, 10.0 - 2.0, 10.0]);
    // The other direction: at +limit with e < 0 the integral unwinds.
    let reference = Reference::at_rest(&[-1.0, 0.0, 0.0, 0.0], Pose::identity());
    pid.torque(
        0.0,
        &Sensed::joints(&[0.0; 4], &[0.0; 4]),
        &reference,
        &[0.5, 0.0, 0.0, 0.0],
        &mut tau,
        &mut zdot,
    )
    .unwrap();
    assert_eq!(zdot[0], -1.0);
}

/// Runs a unit mass ẍ = τ + f under `law` from rest at 0 towards the set point 1 for `tf`
/// seconds (RK4, 1 ms); returns the final error and the final integral state.
fn unit_mass_run(law: &mut dyn Controller, f: f64, tf: f64) -> (f64, Vec<f64>) {
    let nz = law.state_len();
    let reference = Reference::at_rest(&[1.0], Pose::identity());
    let mut x = vec![0.0; 2 + nz]; // [x, ẋ, z]
    let mut rk4 = Rk4::new(x.len());
    let h = 1e-3;
    for k in 0..(tf / h) as usize {
        rk4.step(
            |t, s, ds| {
                let (mut tau, mut zdot) = ([0.0], vec![0.0; nz]);
                law.torque(
                    t,
                    &Sensed::joints(&s[..1], &s[1..2]),
                    &reference,
                    &s[2..],
                    &mut tau,
                    &mut zdot,
                )?;
                ds[0] = s[1];
                ds[1] = tau[0] + f;
                ds[2..].copy_from_slice(&zdot);
                Ok(())
            },
            k as f64 * h,
            &mut x,
            h,
        )
        .unwrap();
    }
    (1.0 - x[0], x[2..].to_vec())
}

#[test]
fn pd_leaves_f_over_kp_and_pid_removes_it() {
    // The course's disturbance rejection (Craig §9.7): ë + kv ė + kp e = f_dist gives the
    // steady-state error e_ss = −f/kp here (the disturbance pushes x forward: e = 1 − x);
    // the integral term removes it.
    let (kp, kv, f) = (100.0, 20.0, 5.0);
    let mut pd = Pd::new(JointGains::new(&[kp], &[kv]).unwrap()).unwrap();
    let (e_pd, _) = unit_mass_run(&mut pd, f, 3.0);
    assert!((e_pd + f / kp).abs() < 1e-6, "PD e_ss = {e_pd}");
    let gains = JointGains::new(&[kp], &[kv])
        .unwrap()
        .with_integral(&[200.0], &[f64::INFINITY])
        .unwrap();
    let mut pid = Pid::new(gains).unwrap();
    let (e_pid, z) = unit_mass_run(&mut pid, f, 10.0);
    assert!(e_pid.abs() < 1e-5, "PID e_ss = {e_pid}");
    assert!((z[0] + f / 200.0).abs() < 1e-5); // ki z = −f at rest
    // A clamp smaller than f/ki keeps part of the error: ki·limit cancels only 2 of the 5 N.
    let gains = JointGains::new(&[kp], &[kv])
        .unwrap()
        .with_integral(&[200.0], &[0.01])
        .unwrap();
    let mut clamped = Pid::new(gains).unwrap();
    let (e_clamped, z) = unit_mass_run(&mut clamped, f, 10.0);
    assert!((e_clamped + (f - 200.0 * 0.01) / kp).abs() < 1e-5, "{e_clamped}");
    assert!(z[0].abs() <= 0.01 + 1e-3); // RK4 may step past the clamp once; then it holds
}

#[test]
fn pd_gravity_holds_the_arm_at_its_set_point() {
    // At q = q_d at rest the law is Ĝ(q): the plant (ABA with gravity) stays at rest.
    let mut rng = Rng::new(1304);
    for arm in [
        zoo::puma560().unwrap(),
        random_arm(&mut rng, 4),
        random_tree(&mut rng),
    ] {
        let n = arm.dof();
        let mut law = PdGravity::new(arm.clone(), JointGains::critical(n, 3.0).unwrap()).unwrap();
        law.check(&arm).unwrap();
        let mut ws = DynamicsWorkspace::new(&arm);
        let q = random_q(&mut rng, &arm);
        let mut tau = vec![0.0; n];
        let reference = Reference::at_rest(&q, Pose::identity());
        law.torque(
            0.0,
            &Sensed::joints(&q, &vec![0.0; n]),
            &reference,
            &[],
            &mut tau,
            &mut [],
        )
        .unwrap();
        let opts = DynamicsOptions::default();
        let qdd =
            forward_dynamics(&arm, &mut ws, &q, &vec![0.0; n], &tau, ForwardMethod::Aba, &opts).unwrap();
        assert!(qdd.amax() < 1e-8, "{}: {}", arm.name(), qdd.amax());
        // Off the set point it adds Ĝ to the PD torques.
        let reference = random_reference(&mut rng, &arm);
        let qd = rng.vector(n, -1.0, 1.0);
        law.torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut tau, &mut [])
            .unwrap();
        let g = gravity(&arm, &mut ws, &q, None).unwrap().clone();
        let mut pd = Pd::new(JointGains::critical(n, 3.0).unwrap()).unwrap();
        let mut pd_tau = vec![0.0; n];
        pd.torque(
            0.0,
            &Sensed::joints(&q, &qd),
            &reference,
            &[],
            &mut pd_tau,
            &mut [],
        )
        .unwrap();
        assert!(max_abs(&DVector::from_vec(tau.clone()), &(DVector::from_vec(pd_tau) + g)) < 1e-10);
    }
}

#[test]
fn gains_are_validated_with_messages_that_name_the_joint() {
    let puma = zoo::puma560().unwrap();
    let err = JointGains::new(&[1.0, 2.0], &[1.0]).unwrap_err();
    assert!(matches!(err, Error::Dimension { .. }), "{err}");
    let err = JointGains::new(&[1.0, f64::NAN], &[1.0, 1.0]).unwrap_err();
    assert!(matches!(err, Error::NonFinite { .. }), "{err}");
    let err = JointGains::new(&[1.0, -2.0], &[1.0, 1.0]).unwrap_err();
    assert!(
        err.to_string().contains("unstable gains") && err.to_string().contains("joint 2"),
        "{err}"
    );
    assert!(JointGains::critical(3, 0.0).is_err());
    // Against a model: the joint's name appears.
    let mut gains = JointGains::critical(6, 4.0).unwrap();
    gains.kv[2] = -1.0;
    let err = gains.check(&puma).unwrap_err().to_string();
    assert!(
        err.contains("joint 3 '") && err.contains("unstable gains"),
        "{err}"
    );
    let err = JointGains::critical(5, 4.0).unwrap().check(&puma).unwrap_err();
    assert_eq!(err, Error::dimension("gains.kp", 5, 6));
    // Computed torque with an integral: s³ + kv s² + kp s + ki must be Hurwitz (kv·kp > ki).
    let gains = JointGains::critical(6, 2.0)
        .unwrap() // kp = 4, kv = 4: kv·kp = 16
        .with_integral(&[1.0, 1.0, 1.0, 1.0, 20.0, 1.0], &[f64::INFINITY; 6])
        .unwrap();
    let err = ComputedTorque::new(puma.clone(), gains).unwrap_err().to_string();
    assert!(
        err.contains("joint 5 '") && err.contains("kv·kp > ki") && err.contains("Hurwitz"),
        "{err}"
    );
    let err = JointGains::new(&[1.0], &[1.0])
        .unwrap()
        .with_integral(&[1.0], &[-1.0])
        .unwrap_err();
    assert!(err.to_string().contains("anti-windup"), "{err}");
    // Pd rejects an integral gain instead of ignoring it.
    let gains = JointGains::new(&[1.0], &[1.0])
        .unwrap()
        .with_integral(&[1.0], &[1.0])
        .unwrap();
    assert!(Pd::new(gains).unwrap_err().to_string().contains("use Pid"));
}

#[test]
fn controllers_check_the_plant_and_their_inputs() {
    let puma = zoo::puma560().unwrap();
    let planar = zoo::planar_2r(1.0, 1.0).unwrap();
    let stanford = zoo::stanford().unwrap();
    let ct = ComputedTorque::new(puma.clone(), JointGains::critical(6, 5.0).unwrap()).unwrap();
    assert!(ct.check(&puma).is_ok());
    let err = ct.check(&planar).unwrap_err().to_string();
    assert!(err.contains("6 joints") && err.contains("has 2"), "{err}");
    let err = ct.check(&stanford).unwrap_err().to_string(); // joint 3 is prismatic there
    assert!(err.contains("joint 3") && err.contains("prismatic"), "{err}");
    assert!(
        Pd::new(JointGains::critical(2, 1.0).unwrap())
            .unwrap()
            .check(&puma)
            .is_err()
    );
    // Wrong lengths and non-finite inputs are errors, not panics.
    let mut law: Box<dyn Controller> = ct.boxed_clone();
    let reference = Reference::at_rest(&[0.0; 6], Pose::identity());
    let mut tau = [0.0; 6];
    let err = law
        .torque(
            0.0,
            &Sensed::joints(&[0.0; 5], &[0.0; 6]),
            &reference,
            &[],
            &mut tau,
            &mut [],
        )
        .unwrap_err();
    assert_eq!(err, Error::dimension("q", 5, 6));
    let err = law
        .torque(
            0.0,
            &Sensed::joints(&[0.0; 6], &[f64::NAN; 6]),
            &reference,
            &[],
            &mut tau,
            &mut [],
        )
        .unwrap_err();
    assert!(matches!(err, Error::NonFinite { .. }));
    let short = Reference::at_rest(&[0.0; 2], Pose::identity());
    let err = law
        .torque(
            0.0,
            &Sensed::joints(&[0.0; 6], &[0.0; 6]),
            &short,
            &[],
            &mut tau,
            &mut [],
        )
        .unwrap_err();
    assert_eq!(err, Error::dimension("reference.q", 2, 6));
    let err = law
        .torque(
            0.0,
            &Sensed::joints(&[0.0; 6], &[0.0; 6]),
            &reference,
            &[0.0],
            &mut tau,
            &mut [],
        )
        .unwrap_err();
    assert_eq!(err, Error::dimension("z", 1, 0));
    let mut pid = Pid::new(JointGains::critical(6, 1.0).unwrap()).unwrap();
    let err = pid
        .torque(
            0.0,
            &Sensed::joints(&[0.0; 6], &[0.0; 6]),
            &reference,
            &[0.0; 6],
            &mut tau,
            &mut [],
        )
        .unwrap_err();
    assert_eq!(err, Error::dimension("zdot", 0, 6));
    assert_eq!(law.name(), "computed-torque");
    assert!(law.report().is_none());
}

// ---------------------------------------------------------------------------------------------
// Cartesian dynamics on a task mask
// ---------------------------------------------------------------------------------------------

const XY: [bool; 6] = [true, true, false, false, false, false];
const XY_WZ: [bool; 6] = [true, true, false, false, false, true];

/// The aligned Jacobian (6×n) at q.
fn aligned_jacobian(model: &Model, q: &[f64]) -> Matrix6xX<f64> {
    let mut j = Matrix6xX::zeros(model.dof());
    jacobian(model, &mut Data::new(model), q, ReferenceFrame::Aligned, &mut j).unwrap();
    j
}

/// J̇q̇ by central differences of the Jacobian along q̇ (independent of Newton–Euler).
fn jdot_qd_numeric(model: &Model, q: &[f64], qd: &[f64]) -> Vector6<f64> {
    let h = 1e-6;
    let shifted = |s: f64| {
        let qs: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + s * b).collect();
        aligned_jacobian(model, &qs)
    };
    let jdot = (shifted(h) - shifted(-h)) / (2.0 * h);
    Vector6::from_column_slice((jdot * DVector::from_column_slice(qd)).as_slice())
}

/// The selected rows of `j` (m×n).
fn rows(j: &Matrix6xX<f64>, mask: [bool; 6]) -> DMatrix<f64> {
    let picked: Vec<usize> = (0..6).filter(|&k| mask[k]).collect();
    DMatrix::from_fn(picked.len(), j.ncols(), |r, c| j[(picked[r], c)])
}

/// The selected entries of `v`.
fn pick(v: &Vector6<f64>, mask: [bool; 6]) -> DVector<f64> {
    DVector::from_iterator(
        mask.iter().filter(|&&s| s).count(),
        (0..6).filter(|&k| mask[k]).map(|k| v[k]),
    )
}

/// The selected block of `m`.
fn block(m: &Matrix6<f64>, mask: [bool; 6]) -> DMatrix<f64> {
    let picked: Vec<usize> = (0..6).filter(|&k| mask[k]).collect();
    DMatrix::from_fn(picked.len(), picked.len(), |r, c| m[(picked[r], picked[c])])
}

#[test]
fn cartesian_dynamics_of_the_planar_2r_in_x_y_has_its_closed_form() {
    // Craig Example 6.7 (M, V, G with gravity along −y) and eq. 5.66 (J): Mₓ = J⁻ᵀ M J⁻¹,
    // Vₓ = J⁻ᵀ(V − M J⁻¹ J̇q̇), Gₓ = J⁻ᵀ G (Craig eq. 6.99), all in closed form.
    let (l1, l2, m1, m2, g) = (1.1, 0.6, 2.0, 0.7, 9.81);
    let arm = zoo::planar_2r_with_masses(l1, l2, m1, m2).unwrap();
    let mut ws = DynamicsWorkspace::new(&arm);
    let options = DynamicsOptions::with_gravity(Vector3::new(0.0, -g, 0.0));
    let mut rng = Rng::new(1310);
    for _ in 0..10 {
        let q = [
            rng.uniform(-3.0, 3.0),
            rng.pick(&[-1.0, 1.0]) * rng.uniform(0.3, 2.8),
        ];
        let qd = rng.vector(2, -2.0, 2.0);
        let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
        let (s12, c12) = ((q[0] + q[1]).sin(), (q[0] + q[1]).cos());
        let m = Matrix2::new(
            l2 * l2 * m2 + 2.0 * l1 * l2 * m2 * c2 + l1 * l1 * (m1 + m2),
            l2 * l2 * m2 + l1 * l2 * m2 * c2,
            l2 * l2 * m2 + l1 * l2 * m2 * c2,
            l2 * l2 * m2,
        );
        let v = Vector2::new(
            -m2 * l1 * l2 * s2 * qd[1] * qd[1] - 2.0 * m2 * l1 * l2 * s2 * qd[0] * qd[1],
            m2 * l1 * l2 * s2 * qd[0] * qd[0],
        );
        let gv = Vector2::new(m2 * l2 * g * c12 + (m1 + m2) * l1 * g * c1, m2 * l2 * g * c12);
        let j = Matrix2::new(-l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12);
        // J̇q̇ of the tip: d/dt of ṗ = J q̇ with q̈ = 0.
        let (w1, w12) = (qd[0], qd[0] + qd[1]);
        let jdqd = Vector2::new(
            -l1 * c1 * w1 * w1 - l2 * c12 * w12 * w12,
            -l1 * s1 * w1 * w1 - l2 * s12 * w12 * w12,
        );
        let j_inv = j.try_inverse().unwrap();
        let mx = j_inv.transpose() * m * j_inv;
        let vx = j_inv.transpose() * (v - m * j_inv * jdqd);
        let gx = j_inv.transpose() * gv;
        let cd = *cartesian_dynamics_masked(&arm, &mut ws, &q, &qd, XY, &options).unwrap();
        assert_eq!((cd.mask(), cd.dim()), (XY, 2));
        let scale = 1.0 + mx.amax();
        assert!(
            (cd.mx.fixed_view::<2, 2>(0, 0) - mx).amax() < 1e-10 * scale,
            "{}",
            cd.mx
        );
        assert!((cd.vx.fixed_rows::<2>(0) - vx).amax() < 1e-9 * (1.0 + vx.amax()));
        assert!((cd.gx.fixed_rows::<2>(0) - gx).amax() < 1e-9 * (1.0 + gx.amax()));
        assert!((cd.jdot_qd.fixed_rows::<2>(0) - jdqd).amax() < 1e-12 * (1.0 + jdqd.amax()));
        // Everything outside the mask is exactly zero.
        for r in 0..6 {
            for c in 0..6 {
                if r >= 2 || c >= 2 {
                    assert_eq!(cd.mx[(r, c)], 0.0);
                }
            }
            if r >= 2 {
                assert_eq!((cd.vx[r], cd.gx[r]), (0.0, 0.0));
            }
        }
    }
}

#[test]
fn cartesian_dynamics_mask_identities() {
    let mut rng = Rng::new(1311);
    let seven = random_arm(&mut rng, 7);
    let cases: Vec<(Model, [bool; 6])> = vec![
        (zoo::planar_2r(1.0, 0.7).unwrap(), XY), // square: M = J_mᵀ Mₓ J_m
        (zoo::planar_3r(1.0, 1.0, 0.5).unwrap(), XY_WZ), // square
        (zoo::planar_3r(1.0, 1.0, 0.5).unwrap(), XY), // redundant
        (seven, [true, true, true, false, false, false]), // redundant, position only
        (zoo::puma560().unwrap(), [true; 6]),    // the unmasked case
        (zoo::stanford().unwrap(), [true, false, true, true, false, true]), // any subset
    ];
    for (arm, mask) in cases {
        let n = arm.dof();
        let mut ws = DynamicsWorkspace::new(&arm);
        let options = DynamicsOptions::default();
        for _ in 0..4 {
            let (q, qd) = (random_q(&mut rng, &arm), rng.vector(n, -1.0, 1.0));
            let cd = *cartesian_dynamics_masked(&arm, &mut ws, &q, &qd, mask, &options).unwrap();
            assert_eq!(cd.mask(), mask, "{}", arm.name());
            let j = aligned_jacobian(&arm, &q);
            let jm = rows(&j, mask);
            let m = mass_matrix(&arm, &mut ws, &q, false).unwrap().clone();
            // Mₓ = (J_m M⁻¹ J_mᵀ)⁻¹ by nalgebra.
            let m_inv = m.clone().cholesky().unwrap().inverse();
            let expected = (&jm * &m_inv * jm.transpose()).try_inverse().unwrap();
            let got = block(&cd.mx, mask);
            assert!(
                (&got - &expected).amax() < 1e-8 * (1.0 + expected.amax()),
                "{}",
                arm.name()
            );
            if jm.nrows() == n {
                // M = J_mᵀ Mₓ J_m, with the full Jacobian and the task-row layout.
                assert!(
                    (j.transpose() * cd.mx * &j - &m).amax() < 1e-8 * (1.0 + m.amax()),
                    "{}",
                    arm.name()
                );
            }
            // F_m = Mₓ ẍ_m + Vₓ + Gₓ under τ = J_mᵀ F_m, with J̇q̇ by differences.
            let f = DVector::from_vec(rng.vector(jm.nrows(), -10.0, 10.0));
            let tau = jm.transpose() * &f;
            let qdd = forward_dynamics(
                &arm,
                &mut ws,
                &q,
                &qd,
                tau.as_slice(),
                ForwardMethod::Aba,
                &options,
            )
            .unwrap()
            .clone();
            let xdd = &jm * qdd + pick(&jdot_qd_numeric(&arm, &q, &qd), mask);
            // The differences' error (~1e-8 in ẍ) is amplified by Mₓ.
            let tol = 1e-7 * (1.0 + f.amax() + got.amax() * (1.0 + xdd.amax()));
            let predicted = &got * xdd + pick(&cd.vx, mask) + pick(&cd.gx, mask);
            assert!(
                (&predicted - &f).amax() < tol,
                "{}: {}",
                arm.name(),
                (&predicted - &f).amax()
            );
        }
    }
}

#[test]
fn cartesian_dynamics_on_too_many_rows_suggests_a_mask() {
    let arm = zoo::planar_3r(1.0, 1.0, 0.5).unwrap();
    let mut ws = DynamicsWorkspace::new(&arm);
    let options = DynamicsOptions::default();
    let (q, qd) = ([0.2, 0.9, -0.4], [0.0; 3]);
    let err = cartesian_dynamics(&arm, &mut ws, &q, &qd, &options).unwrap_err();
    assert!(matches!(err, Error::Singular { .. }));
    assert!(
        err.to_string()
            .contains("the arm has 3 joints; pass a mask with at most 3 task rows"),
        "{err}"
    );
    let err = cartesian_dynamics_masked(&arm, &mut ws, &q, &qd, [false; 6], &options).unwrap_err();
    assert!(matches!(err, Error::InvalidArgument { .. }), "{err}");
    // Three rows the planar arm cannot move (z, ωx, ωy): rank 0.
    let err = cartesian_dynamics_masked(
        &arm,
        &mut ws,
        &q,
        &qd,
        [false, false, true, true, true, false],
        &options,
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("z, ωx, ωy") && err.to_string().contains("singular"),
        "{err}"
    );
    // The stretched arm is singular in x, y, ωz.
    let err = cartesian_dynamics_masked(&arm, &mut ws, &[0.3, 0.0, 0.0], &qd, XY_WZ, &options).unwrap_err();
    assert!(matches!(err, Error::Singular { .. }), "{err}");
}

// ---------------------------------------------------------------------------------------------
// Cartesian schemes (Craig Figs. 10.12–10.15)
// ---------------------------------------------------------------------------------------------

const XYZ: [bool; 6] = [true, true, true, false, false, false];

fn tool_pose(model: &Model, q: &[f64]) -> Pose {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q).unwrap();
    data.tool_pose
}

/// A Cartesian reference near the tool's pose at `q`: displaced by a known `dp` (m) and turned
/// by a known rotation vector `w` (world axes), so the pose error is [dp; w] by construction;
/// random twist and acceleration.
fn cartesian_reference(rng: &mut Rng, model: &Model, q: &[f64]) -> (Reference, Vector6<f64>) {
    let pose = tool_pose(model, q);
    let (dp, w) = (rng.vector3(0.05), rng.vector3(0.1));
    let desired = Pose::from_parts(
        Translation3::from(pose.translation.vector + dp),
        rotation_from_rotation_vector(&w) * pose.rotation,
    );
    let reference = Reference {
        twist: Vector6::from_column_slice(&rng.vector(6, -0.5, 0.5)),
        acceleration: Vector6::from_column_slice(&rng.vector(6, -1.0, 1.0)),
        ..Reference::at_rest(q, desired)
    };
    (reference, Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z))
}

/// J q̇ by central differences of the forward kinematics (the numeric Jacobian).
fn twist_numeric(model: &Model, q: &[f64], qd: &[f64]) -> Vector6<f64> {
    let mut j = Matrix6xX::zeros(model.dof());
    let mut data = Data::new(model);
    jacobian_numeric(
        model,
        &mut data,
        q,
        ReferenceFrame::Aligned,
        Difference::Central,
        1e-6,
        &mut j,
    )
    .unwrap();
    j * DVector::from_column_slice(qd)
}

fn masked6(v: Vector6<f64>, mask: [bool; 6]) -> Vector6<f64> {
    Vector6::from_fn(|k, _| if mask[k] { v[k] } else { 0.0 })
}

fn random_cartesian_gains(rng: &mut Rng, mask: [bool; 6]) -> CartesianGains {
    let kp = Vector6::from_column_slice(&rng.vector(6, 10.0, 100.0));
    let kv = Vector6::from_column_slice(&rng.vector(6, 2.0, 20.0));
    CartesianGains::new(kp, kv).unwrap().with_mask(mask).unwrap()
}

#[test]
fn transpose_jacobian_applies_the_statics_of_the_cartesian_force() {
    // Craig Fig. 10.13: τ = Jᵀ F + Ĝ with F = Kp e_x + Kv ė_x; Jᵀ F by the statics module, e_x
    // known by construction, ė_x from the numeric Jacobian.
    let mut rng = Rng::new(1320);
    let cases = vec![
        (zoo::puma560().unwrap(), [true; 6]),
        (random_arm(&mut rng, 7), [true; 6]),
        (zoo::planar_3r(1.0, 1.0, 0.5).unwrap(), XY_WZ),
        (zoo::stanford().unwrap(), XYZ),
        (zoo::planar_2r(1.0, 1.0).unwrap(), [true; 6]), // more rows than joints: still defined
    ];
    for (arm, mask) in cases {
        let n = arm.dof();
        let gains = random_cartesian_gains(&mut rng, mask);
        let mut law = TransposeJacobian::new(arm.clone(), gains).unwrap();
        law.check(&arm).unwrap();
        let mut ws = DynamicsWorkspace::new(&arm);
        for _ in 0..4 {
            let (q, qd) = (random_q(&mut rng, &arm), rng.vector(n, -1.0, 1.0));
            let (reference, e) = cartesian_reference(&mut rng, &arm, &q);
            let mut tau = vec![0.0; n];
            law.torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut tau, &mut [])
                .unwrap();
            let ed = reference.twist - twist_numeric(&arm, &q, &qd);
            let f = masked6(gains.kp.component_mul(&e) + gains.kv.component_mul(&ed), mask);
            let jt_f = jacobian_transpose_torques(
                &arm,
                &mut Data::new(&arm),
                &q,
                f.as_slice(),
                ReferenceFrame::Aligned,
            )
            .unwrap();
            let expected = jt_f + gravity(&arm, &mut ws, &q, None).unwrap();
            assert!(
                max_abs(&DVector::from_vec(tau), &expected) < 1e-6 * (1.0 + expected.amax()),
                "{}",
                arm.name()
            );
        }
        assert_eq!(law.singularity().evaluations, 4);
        assert_eq!(law.singularity().damped, 0);
        assert!(law.report().unwrap().starts_with("transpose-jacobian"));
    }
}

/// A strictly Cartesian arm: three prismatic joints along world x, y, z, a 2 kg box each, the
/// tool at the last joint frame. Its aligned Jacobian is [I; 0].
fn cartesian_ppp() -> Model {
    let world = [
        Pose::from_parts(Translation3::identity(), rot_y(FRAC_PI_2)), // z → x
        Pose::from_parts(Translation3::identity(), rot_x(-FRAC_PI_2)), // z → y
        Pose::identity(),
    ];
    let mut builder = ModelBuilder::new("ppp");
    for i in 0..3usize {
        let joint = Joint {
            name: format!("d{}", i + 1),
            kind: JointKind::Prismatic,
            parent: i.checked_sub(1),
            placement: if i == 0 {
                world[0]
            } else {
                world[i - 1].inverse() * world[i]
            },
            link_frame: Pose::identity(),
            limits: Limits::default(),
            drive: Drive::default(),
        };
        builder = builder.joint(joint, Inertial::solid_box(2.0, 0.2, 0.2, 0.2));
    }
    builder.build().unwrap()
}

#[test]
fn strictly_cartesian_arm_makes_the_inverse_and_transpose_schemes_agree() {
    // Craig §10.7: for a strictly Cartesian manipulator Jᵀ = J⁻¹, so Figs. 10.12 and 10.13
    // give the same torques with matching gains.
    let arm = cartesian_ppp();
    let mut rng = Rng::new(1321);
    let q = rng.vector(3, -0.5, 0.5);
    let j = aligned_jacobian(&arm, &q);
    let mut identity = Matrix6xX::zeros(3);
    identity.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
    assert!((&j - identity).amax() < 1e-15, "{j}");
    // Its Cartesian mass matrix on [x, y, z] is M itself.
    let mut ws = DynamicsWorkspace::new(&arm);
    let cd =
        *cartesian_dynamics_masked(&arm, &mut ws, &q, &[0.0; 3], XYZ, &DynamicsOptions::default()).unwrap();
    let m = mass_matrix(&arm, &mut ws, &q, false).unwrap().clone();
    assert!((block(&cd.mx, XYZ) - m).amax() < 1e-12);
    let gains = random_cartesian_gains(&mut rng, XYZ);
    let servo = JointGains::new(&gains.kp.as_slice()[..3], &gains.kv.as_slice()[..3]).unwrap();
    let mut inverse = InverseJacobian::new(arm.clone(), servo, XYZ).unwrap();
    let mut transpose = TransposeJacobian::new(arm.clone(), gains).unwrap();
    for _ in 0..5 {
        let (q, qd) = (rng.vector(3, -0.5, 0.5), rng.vector(3, -1.0, 1.0));
        let (reference, _) = cartesian_reference(&mut rng, &arm, &q);
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        inverse
            .torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut a, &mut [])
            .unwrap();
        transpose
            .torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut b, &mut [])
            .unwrap();
        assert!(
            (0..3).all(|i| (a[i] - b[i]).abs() < 1e-12 * (1.0 + b[i].abs())),
            "{a:?} {b:?}"
        );
        assert!(b[2].abs() > 1.0); // both carry Ĝ of the vertical joint
    }
}

#[test]
fn inverse_jacobian_maps_the_errors_through_the_pseudo_inverse() {
    // Craig Fig. 10.12 with nalgebra's SVD pseudo-inverse as the reference: δθ = J_m⁺ e_x,
    // δθ̇ = J_m⁺ ė_x, τ = Kp δθ + Kv δθ̇ + Ĝ; and J_m δθ = e_x when J_m has full row rank.
    let mut rng = Rng::new(1322);
    let cases = vec![
        (zoo::puma560().unwrap(), [true; 6]),
        (zoo::planar_2r(1.0, 0.7).unwrap(), XY),
        (zoo::planar_3r(1.0, 1.0, 0.5).unwrap(), XY), // redundant: minimum norm
        (zoo::iiwa14().unwrap(), [true; 6]),          // redundant
        (random_arm(&mut rng, 7), XYZ),
        (zoo::planar_2r(1.0, 0.7).unwrap(), XY_WZ), // more rows than joints: least squares
    ];
    for (arm, mask) in cases {
        let n = arm.dof();
        let servo = JointGains::new(&rng.vector(n, 10.0, 100.0), &rng.vector(n, 1.0, 10.0)).unwrap();
        let mut law = InverseJacobian::new(arm.clone(), servo.clone(), mask).unwrap();
        let mut ws = DynamicsWorkspace::new(&arm);
        let mut checked = 0;
        for _ in 0..8 {
            let (q, qd) = (random_q(&mut rng, &arm), rng.vector(n, -1.0, 1.0));
            let (reference, e) = cartesian_reference(&mut rng, &arm, &q);
            let mut tau = vec![0.0; n];
            let damped_before = law.singularity().damped;
            law.torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut tau, &mut [])
                .unwrap();
            if law.singularity().damped > damped_before {
                continue; // near a singularity: damped on purpose, checked below
            }
            let jm = rows(&aligned_jacobian(&arm, &q), mask);
            let pinv = jm.clone().pseudo_inverse(1e-12).unwrap();
            let dtheta = &pinv * pick(&e, mask);
            let ed = reference.twist - twist_numeric(&arm, &q, &qd);
            let dtheta_dot = &pinv * pick(&ed, mask);
            let scale = 1.0 + dtheta.amax();
            assert!(
                max_abs(&DVector::from_column_slice(law.joint_error()), &dtheta) < 1e-8 * scale,
                "{}",
                arm.name()
            );
            if jm.nrows() <= n {
                assert!(
                    max_abs(&(&jm * &dtheta), &pick(&e, mask)) < 1e-9,
                    "{}",
                    arm.name()
                );
            }
            let g = gravity(&arm, &mut ws, &q, None).unwrap();
            let expected = servo.kp.component_mul(&dtheta) + servo.kv.component_mul(&dtheta_dot) + g;
            assert!(
                max_abs(&DVector::from_vec(tau), &expected) < 1e-6 * (1.0 + expected.amax()),
                "{}",
                arm.name()
            );
            checked += 1;
        }
        assert!(checked >= 4, "{}: only {checked} regular samples", arm.name());
    }
}

#[test]
fn cartesian_computed_torque_with_the_exact_model_gives_the_servo_acceleration() {
    // Craig Figs. 10.14/10.15: with the exact model, τ = Jᵀ(Mₓ F′ + Vₓ + Gₓ) makes the tool
    // accelerate as J q̈ + J̇q̇ = F′ on the task rows. The plant is ABA with friction and rotors;
    // J̇q̇ comes from differences of the Jacobian.
    let mut rng = Rng::new(1323);
    let cases = vec![
        (zoo::puma560().unwrap(), [true; 6]),
        (zoo::stanford().unwrap(), [true; 6]),
        (zoo::iiwa14().unwrap(), [true; 6]), // redundant: null-space damping on
        (random_arm(&mut rng, 7), XYZ),      // redundant, position only
        (zoo::planar_2r(1.0, 0.7).unwrap(), XY), // square
        (zoo::planar_3r(1.0, 1.0, 0.5).unwrap(), XY_WZ), // square
        (zoo::planar_3r(1.0, 1.0, 0.5).unwrap(), XY), // redundant
        (random_tree(&mut rng), XYZ),
    ];
    for (arm, mask) in cases {
        let n = arm.dof();
        let gains = random_cartesian_gains(&mut rng, mask);
        let mut law = CartesianComputedTorque::new(arm.clone(), gains).unwrap();
        law.check(&arm).unwrap();
        assert!(law.null_damping() > 0.0);
        let mut plant = DynamicsWorkspace::new(&arm);
        let mut checked = 0;
        for _ in 0..8 {
            let (q, qd) = (random_q(&mut rng, &arm), rng.vector(n, -1.0, 1.0));
            let (reference, e) = cartesian_reference(&mut rng, &arm, &q);
            let mut tau = vec![0.0; n];
            let damped_before = law.singularity().damped;
            law.torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut tau, &mut [])
                .unwrap();
            if law.singularity().damped > damped_before {
                continue;
            }
            let qdd = forward_dynamics(&arm, &mut plant, &q, &qd, &tau, ForwardMethod::Aba, &PLANT)
                .unwrap()
                .clone();
            let j = aligned_jacobian(&arm, &q);
            let xdd = Vector6::from_column_slice((&j * qdd).as_slice()) + jdot_qd_numeric(&arm, &q, &qd);
            let ed = reference.twist - twist_numeric(&arm, &q, &qd);
            let servo = masked6(
                reference.acceleration + gains.kv.component_mul(&ed) + gains.kp.component_mul(&e),
                mask,
            );
            assert!((law.servo_acceleration() - servo).amax() < 1e-6 * (1.0 + servo.amax()));
            let error = (masked6(xdd, mask) - servo).amax();
            assert!(error < 1e-5 * (1.0 + servo.amax()), "{}: {error}", arm.name());
            checked += 1;
        }
        assert!(checked >= 4, "{}: only {checked} regular samples", arm.name());
    }
}

#[test]
fn null_space_damping_leaves_the_task_alone_and_stops_the_self_motion() {
    let arm = zoo::planar_3r(1.0, 1.0, 0.5).unwrap();
    let n = 3;
    let gains = CartesianGains::critical(6.0).unwrap().with_mask(XY).unwrap();
    let k = 4.0;
    let mut damped = CartesianComputedTorque::new(arm.clone(), gains)
        .unwrap()
        .with_null_damping(k)
        .unwrap();
    let mut free = CartesianComputedTorque::new(arm.clone(), gains)
        .unwrap()
        .with_null_damping(0.0)
        .unwrap();
    let mut rng = Rng::new(1324);
    let mut ws = DynamicsWorkspace::new(&arm);
    for _ in 0..5 {
        let (q, qd) = (random_q(&mut rng, &arm), rng.vector(n, -1.0, 1.0));
        let (reference, _) = cartesian_reference(&mut rng, &arm, &q);
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        damped
            .torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut a, &mut [])
            .unwrap();
        free.torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut b, &mut [])
            .unwrap();
        if damped.singularity().damped > 0 {
            continue;
        }
        let tau_null = DVector::from_vec(a) - DVector::from_vec(b);
        // −k (M − J_mᵀ Mₓ J_m) q̇ with M and Mₓ = (J_m M⁻¹ J_mᵀ)⁻¹ by nalgebra
        let m = mass_matrix(&arm, &mut ws, &q, true).unwrap().clone();
        let jm = rows(&aligned_jacobian(&arm, &q), XY);
        let m_inv = m.clone().cholesky().unwrap().inverse();
        let mx = (&jm * &m_inv * jm.transpose()).try_inverse().unwrap();
        let qdv = DVector::from_vec(qd);
        let expected = -(&m - jm.transpose() * &mx * &jm) * &qdv * k;
        assert!(max_abs(&tau_null, &expected) < 1e-9 * (1.0 + expected.amax()));
        assert!((&jm * &m_inv * &tau_null).amax() < 1e-9 * (1.0 + tau_null.amax())); // no task acceleration
        assert!(qdv.dot(&tau_null) <= 1e-12); // it only dissipates
    }
    // Closed loop: hold the tool still while the arm starts in pure self-motion.
    let q0 = [0.3, 1.1, -0.7];
    let jm = rows(&aligned_jacobian(&arm, &q0), XY);
    let (r0, r1): (Vector3<f64>, Vector3<f64>) = (
        Vector3::new(jm[(0, 0)], jm[(0, 1)], jm[(0, 2)]),
        Vector3::new(jm[(1, 0)], jm[(1, 1)], jm[(1, 2)]),
    );
    let qd0 = r0.cross(&r1).normalize() * 0.8; // J_m q̇₀ = 0
    let reference = Reference::at_rest(&q0, tool_pose(&arm, &q0));
    let run = |law: &mut CartesianComputedTorque| {
        let mut x = [q0[0], q0[1], q0[2], qd0.x, qd0.y, qd0.z];
        let mut rk4 = Rk4::new(6);
        let mut plant = DynamicsWorkspace::new(&arm);
        let h = 2e-3;
        for step in 0..1000 {
            rk4.step(
                |t, s, ds| {
                    let mut tau = [0.0; 3];
                    law.torque(
                        t,
                        &Sensed::joints(&s[..3], &s[3..]),
                        &reference,
                        &[],
                        &mut tau,
                        &mut [],
                    )?;
                    let qdd = forward_dynamics(
                        &arm,
                        &mut plant,
                        &s[..3],
                        &s[3..],
                        &tau,
                        ForwardMethod::Aba,
                        &PLANT,
                    )?;
                    ds[..3].copy_from_slice(&s[3..]);
                    ds[3..].copy_from_slice(qdd.as_slice());
                    Ok(())
                },
                step as f64 * h,
                &mut x,
                h,
            )
            .unwrap();
        }
        let speed = Vector3::new(x[3], x[4], x[5]).norm();
        let drift = (tool_pose(&arm, &x[..3]).translation.vector - reference.pose.translation.vector).norm();
        (speed, drift)
    };
    let (speed_free, drift_free) = run(&mut free);
    let (speed_damped, drift_damped) = run(&mut damped);
    // Undamped the self-motion goes on; damped it dies out (e^{−kt} at most, t = 2 s).
    assert!(speed_free > 0.2, "undamped self-motion speed {speed_free}");
    assert!(speed_damped < 1e-2, "damped self-motion speed {speed_damped}");
    assert!(
        drift_free < 1e-3 && drift_damped < 1e-3,
        "{drift_free} {drift_damped}"
    );
}

#[test]
fn near_a_singularity_the_torques_stay_finite_and_the_report_says_so() {
    // The planar 2R arm stretched along x has lost the x direction (Craig §5.9). Ask for 5 cm
    // along x there: undamped, the inverse-Jacobian torques grow as 1/σ_min; damped they stay
    // bounded, and the report names the rows, the time and the damped count.
    let arm = zoo::planar_2r(1.0, 1.0).unwrap();
    let servo = JointGains::new(&[50.0, 50.0], &[5.0, 5.0]).unwrap();
    let reference_at = |q: &[f64]| {
        let pose = tool_pose(&arm, q);
        let target = Pose::from_parts(
            Translation3::from(pose.translation.vector + Vector3::x() * 0.05),
            pose.rotation,
        );
        Reference::at_rest(q, target)
    };
    let near = [0.0, 1e-4];
    let mut undamped = InverseJacobian::new(arm.clone(), servo.clone(), XY)
        .unwrap()
        .with_damping(0.0)
        .unwrap();
    let mut tau = [0.0; 2];
    undamped
        .torque(
            0.0,
            &Sensed::joints(&near, &[0.0; 2]),
            &reference_at(&near),
            &[],
            &mut tau,
            &mut [],
        )
        .unwrap();
    assert!(tau.iter().any(|t| t.abs() > 1e4), "undamped {tau:?}");
    let mut law = InverseJacobian::new(arm.clone(), servo.clone(), XY).unwrap();
    let mut cct = CartesianComputedTorque::new(
        arm.clone(),
        CartesianGains::critical(5.0).unwrap().with_mask(XY).unwrap(),
    )
    .unwrap();
    let mut tjt = TransposeJacobian::new(
        arm.clone(),
        CartesianGains::critical(5.0).unwrap().with_mask(XY).unwrap(),
    )
    .unwrap();
    for (k, q2) in [0.8, 1e-3, 1e-7, 0.0, 0.5].into_iter().enumerate() {
        let q = [0.0, q2];
        let t = 0.1 * k as f64;
        let reference = reference_at(&q);
        for law in [&mut law as &mut dyn Controller, &mut cct, &mut tjt] {
            law.torque(
                t,
                &Sensed::joints(&q, &[0.0; 2]),
                &reference,
                &[],
                &mut tau,
                &mut [],
            )
            .unwrap();
            assert!(
                tau.iter().all(|t| t.is_finite() && t.abs() < 1e3),
                "{} at q₂ = {q2}: {tau:?}",
                law.name()
            );
        }
    }
    let report = law.singularity();
    assert_eq!(report.evaluations, 5);
    assert_eq!(report.damped, 3); // q₂ = 1e-3, 1e-7, 0
    assert!(
        report.min_ratio < 1e-12 && (report.t_at_min - 0.3).abs() < 1e-12,
        "{report:?}"
    );
    let sentence = law.report().unwrap();
    assert!(
        sentence.contains("(x, y)")
            && sentence.contains("t = 0.3000 s")
            && sentence.contains("3 evaluations"),
        "{sentence}"
    );
    assert!(
        cct.report().unwrap().contains("damped"),
        "{}",
        cct.report().unwrap()
    );
    // A clone for another run starts a fresh report; so does clear_report.
    assert!(law.boxed_clone().report().is_none() && cct.boxed_clone().report().is_none());
    law.clear_report();
    assert!(law.report().is_none() && law.singularity().evaluations == 0);
    assert!(
        tjt.report().unwrap().contains("needs no inverse"),
        "{}",
        tjt.report().unwrap()
    );
    // The Puma's wrist is singular at q = 0: all three schemes stay finite on all six rows.
    let puma = zoo::puma560().unwrap();
    let q = [0.0; 6];
    let reference = Reference::at_rest(&q, tool_pose(&puma, &[0.1, -0.2, 0.1, 0.3, 0.2, 0.1]));
    let gains = CartesianGains::critical(4.0).unwrap();
    let mut laws: Vec<Box<dyn Controller>> = vec![
        Box::new(
            InverseJacobian::new(puma.clone(), JointGains::critical(6, 4.0).unwrap(), [true; 6]).unwrap(),
        ),
        Box::new(TransposeJacobian::new(puma.clone(), gains).unwrap()),
        Box::new(CartesianComputedTorque::new(puma.clone(), gains).unwrap()),
    ];
    for law in laws.iter_mut() {
        let mut tau = [0.0; 6];
        law.torque(
            0.0,
            &Sensed::joints(&q, &[0.1; 6]),
            &reference,
            &[],
            &mut tau,
            &mut [],
        )
        .unwrap();
        assert!(
            tau.iter().all(|t| t.is_finite() && t.abs() < 1e4),
            "{}: {tau:?}",
            law.name()
        );
        assert!(law.report().unwrap().contains("σ_min/σ_max"));
    }
}

#[test]
fn cartesian_controllers_reject_what_they_cannot_do() {
    let planar = zoo::planar_2r(1.0, 1.0).unwrap();
    let err = CartesianComputedTorque::new(
        planar.clone(),
        CartesianGains::critical(5.0).unwrap().with_mask(XY_WZ).unwrap(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("the arm has 2 joints; pass a mask with at most 2 task rows"),
        "{err}"
    );
    let mut kp = Vector6::repeat(1.0);
    kp[4] = -1.0;
    let err = CartesianGains::new(kp, Vector6::zeros()).unwrap_err().to_string();
    assert!(
        err.contains("task row ωy") && err.contains("unstable gains"),
        "{err}"
    );
    assert!(
        CartesianGains::critical(1.0)
            .unwrap()
            .with_mask([false; 6])
            .is_err()
    );
    assert!(CartesianGains::critical(1.0).unwrap().with_damping(1.5).is_err());
    assert!(
        CartesianGains::critical(1.0)
            .unwrap()
            .with_damping(f64::NAN)
            .is_err()
    );
    let with_ki = JointGains::new(&[1.0; 2], &[1.0; 2])
        .unwrap()
        .with_integral(&[1.0; 2], &[1.0; 2])
        .unwrap();
    assert!(InverseJacobian::new(planar.clone(), with_ki, XY).is_err());
    let mut law = TransposeJacobian::new(
        planar.clone(),
        CartesianGains::critical(1.0).unwrap().with_mask(XY).unwrap(),
    )
    .unwrap();
    assert!(law.check(&zoo::puma560().unwrap()).is_err());
    let mut reference = Reference::at_rest(&[0.0; 2], Pose::identity());
    reference.twist[1] = f64::NAN;
    let err = law
        .torque(
            0.0,
            &Sensed::joints(&[0.0; 2], &[0.0; 2]),
            &reference,
            &[],
            &mut [0.0; 2],
            &mut [],
        )
        .unwrap_err();
    assert!(matches!(err, Error::NonFinite { .. }), "{err}");
}

// ---------------------------------------------------------------------------------------------
// No allocation per torque call
// ---------------------------------------------------------------------------------------------

/// Counts the allocations of the current thread (tests run on several threads at once).
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

unsafe impl std::alloc::GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { std::alloc::System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { std::alloc::System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn torque_calls_do_not_allocate() {
    let puma = zoo::puma560().unwrap();
    let iiwa = zoo::iiwa14().unwrap();
    let gains = CartesianGains::critical(5.0).unwrap();
    let pid_gains = JointGains::critical(6, 5.0)
        .unwrap()
        .with_integral(&[1.0; 6], &[0.1; 6])
        .unwrap();
    let laws: Vec<(Box<dyn Controller>, &Model)> = vec![
        (
            Box::new(Pd::new(JointGains::critical(6, 5.0).unwrap()).unwrap()),
            &puma,
        ),
        (Box::new(Pid::new(pid_gains.clone()).unwrap()), &puma),
        (
            Box::new(PdGravity::new(puma.clone(), JointGains::critical(6, 5.0).unwrap()).unwrap()),
            &puma,
        ),
        (
            Box::new(ComputedTorque::new(puma.clone(), pid_gains).unwrap()),
            &puma,
        ),
        (
            Box::new(
                InverseJacobian::new(puma.clone(), JointGains::critical(6, 5.0).unwrap(), [true; 6]).unwrap(),
            ),
            &puma,
        ),
        (
            Box::new(TransposeJacobian::new(puma.clone(), gains).unwrap()),
            &puma,
        ),
        (
            Box::new(CartesianComputedTorque::new(puma.clone(), gains).unwrap()),
            &puma,
        ),
        (
            Box::new(CartesianComputedTorque::new(iiwa.clone(), gains).unwrap()),
            &iiwa,
        ), // null space
    ];
    // The counter sees an allocation of this thread.
    let before = ALLOCATIONS.with(|c| c.get());
    drop(std::hint::black_box(vec![0u8; 16]));
    assert!(ALLOCATIONS.with(|c| c.get()) > before);
    for (mut law, model) in laws {
        let n = model.dof();
        let q: Vec<f64> = (0..n).map(|i| 0.2 + 0.1 * i as f64).collect();
        let (qd, z) = (vec![0.1; n], vec![0.01; law.state_len()]);
        let reference = Reference::at_rest(&vec![0.3; n], tool_pose(model, &vec![0.3; n]));
        let (mut tau, mut zdot) = (vec![0.0; n], vec![0.0; law.state_len()]);
        law.torque(0.0, &Sensed::joints(&q, &qd), &reference, &z, &mut tau, &mut zdot)
            .unwrap(); // warm up
        let before = ALLOCATIONS.with(|c| c.get());
        for k in 0..10 {
            law.torque(
                k as f64 * 1e-3,
                &Sensed::joints(&q, &qd),
                &reference,
                &z,
                &mut tau,
                &mut zdot,
            )
            .unwrap();
        }
        let allocations = ALLOCATIONS.with(|c| c.get()) - before;
        assert_eq!(
            allocations,
            0,
            "{} allocated {allocations} times in 10 calls",
            law.name()
        );
    }
}
