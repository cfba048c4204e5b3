//! Contacts and the wrench sensor in the closed-loop simulator, each against a reference that
//! is not the contact code: the closed-form solution of the contact's spring-damper
//! (restitution), free flight, energy bookkeeping, the analytic deceleration of Coulomb and
//! viscous friction, finite-difference Jacobians of a named frame, the first-order filter's
//! step response and stationary variance, and statics at an equilibrium against a wall.

mod common;

use std::f64::consts::{FRAC_PI_2, TAU};

use common::Constant;
use jointspace::control::{Controller, Reference, Sensed};
use jointspace::drives::WrenchSensor;
use jointspace::dynamics::{DynamicsOptions, DynamicsWorkspace, inverse_dynamics};
use jointspace::kinematics::{ReferenceFrame, forward_kinematics, frame_pose, jacobian};
use jointspace::model::{Drive, Joint, JointKind, Limits, ModelBuilder, zoo};
use jointspace::sim::{
    ContactPoint, Disturbance, DisturbanceKind, Plane, ReferenceSource, SimLog, SimOptions, simulate,
};
use jointspace::spatial::{Inertial, Pose};
use jointspace::{Data, Model, Result};
use nalgebra::{DVector, Matrix6xX, Rotation3, Translation3, Vector3, Vector6};

const G: f64 = 9.81;

fn dv(v: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(v)
}

/// A prismatic joint along the local z of `placement`, ideal drive, no limits.
fn slide(name: &str, parent: Option<usize>, placement: Pose) -> Joint {
    Joint {
        name: name.into(),
        kind: JointKind::Prismatic,
        parent,
        placement,
        link_frame: Pose::identity(),
        limits: Limits::default(),
        drive: Drive::default(),
    }
}

/// A 1-DoF prismatic joint along world z carrying `mass` kg (the tool at its origin, so the
/// tool height is q), under gravity `g` along −z.
fn falling_mass(mass: f64, g: f64) -> Model {
    ModelBuilder::new("mass")
        .joint(
            slide("z", None, Pose::identity()),
            Inertial::point_mass(mass, Vector3::zeros()),
        )
        .gravity(Vector3::new(0.0, 0.0, -g))
        .build()
        .unwrap()
}

/// The floor z = 0, normal +z.
fn floor(stiffness: f64, damping: f64) -> Plane {
    Plane::new(Vector3::zeros(), Vector3::z(), stiffness, damping).unwrap()
}

/// Runs `plant` with zero torque from `q0`, `qd0`.
fn passive(plant: &Model, q0: &[f64], qd0: &[f64], options: SimOptions) -> SimLog {
    let n = plant.dof();
    let options = SimOptions {
        q0: Some(dv(q0)),
        qd0: Some(dv(qd0)),
        ..options
    };
    simulate(
        plant,
        &mut Constant(vec![0.0; n]),
        &ReferenceSource::Setpoint(dv(q0)),
        &options,
    )
    .unwrap()
}

/// The first root of `f` in (a, b) by bisection, given f(a) > 0 > f(b).
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    assert!(f(a) > 0.0 && f(b) < 0.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(m) > 0.0 { a = m } else { b = m }
    }
    0.5 * (a + b)
}

/// A mass hitting the floor at v_in (no gravity) is a free linear oscillator while it
/// touches: m δ̈ + b δ̇ + k δ = 0, δ(0) = 0, δ̇(0) = v_in, so (underdamped, σ = b / 2m,
/// ω_d = √(k/m − σ²)) δ = v_in e^(−σt) sin(ω_d t) / ω_d. It leaves when the contact force
/// k δ + b δ̇ first returns to zero (the surface never pulls), found here by bisection on the
/// closed form, with speed |δ̇| there: the restitution e = |δ̇(t_s)| / v_in. The simulated exit
/// speed (the constant speed of the free flight after it) agrees within 0.5 % (here 3·10⁻⁵).
#[test]
fn bounce_has_the_restitution_of_the_spring_damper() {
    let (m, k, b, v_in) = (2.0, 2e4, 40.0, 1.5);
    let plant = falling_mass(m, 0.0);
    let sigma = b / (2.0 * m);
    let wd = (k / m - sigma * sigma).sqrt();
    let delta = |t: f64| v_in * (-sigma * t).exp() * (wd * t).sin() / wd;
    let delta_dot = |t: f64| v_in * (-sigma * t).exp() * ((wd * t).cos() - sigma / wd * (wd * t).sin());
    let force = |t: f64| k * delta(t) + b * delta_dot(t);
    let t_s = bisect(force, 1e-9, std::f64::consts::PI / wd);
    let restitution = delta_dot(t_s).abs() / v_in;

    let z0 = 0.01;
    let t_hit = z0 / v_in;
    let options = SimOptions {
        tf: t_hit + t_s + 0.05,
        dt: 1e-5,
        surfaces: vec![floor(k, b)],
        ..SimOptions::default()
    };
    let log = passive(&plant, &[z0], &[-v_in], options);
    let exit = log.qd[log.len() - 1];
    let simulated = exit / v_in;
    eprintln!(
        "restitution: closed form {restitution:.6} (separation {:.3} ms after impact), simulated {simulated:.6}",
        1e3 * t_s
    );
    assert!(exit > 0.0, "it bounces back up");
    assert!((simulated / restitution - 1.0).abs() < 5e-3);
    // The surface only pushes: the force on it is along −n, never along +n.
    assert!(
        log.contact_force
            .chunks(3)
            .all(|f| f[2] <= 0.0 && f[0] == 0.0 && f[1] == 0.0)
    );
    // While it touches, the force on the surface is the spring-damper's: −(k δ − b ż) n.
    for r in (0..log.len()).filter(|&r| log.in_contact[r] == 1.0) {
        let (z, zd) = (log.q[r], log.qd[r]);
        let expected = -(k * (-z) - b * zd);
        assert!(
            (log.contact_force[3 * r + 2] - expected).abs() < 1e-9 * k,
            "row {r}"
        );
    }
    // It separates with δ > 0 still (the force reached zero first), then flies freely.
    let contact_rows: Vec<usize> = (0..log.len()).filter(|&r| log.in_contact[r] == 1.0).collect();
    let last = *contact_rows.last().unwrap();
    assert!(
        log.q[last + 1] < 0.0,
        "the force vanishes while the point is still behind the plane"
    );
    let t_leave = log.t[last];
    assert!(
        (t_leave - (t_hit + t_s)).abs() < 2e-5,
        "leaves at {t_leave}, closed form {}",
        t_hit + t_s
    );
}

/// Above the floor nothing touches: the log's contact force and flags are zero and the motion
/// is free flight, z = z₀ + v₀ t − g t² / 2 (to round-off of RK4, exact on a quadratic).
#[test]
fn no_force_without_contact_and_free_flight() {
    let plant = falling_mass(1.5, G);
    let (z0, v0) = (0.2, 1.0);
    let options = SimOptions {
        tf: 0.3, // z(0.3 s) = 0.06 m, still above the floor
        dt: 1e-3,
        surfaces: vec![floor(1e4, 50.0)],
        ..SimOptions::default()
    };
    let log = passive(&plant, &[z0], &[v0], options);
    assert!(log.contact_force.iter().all(|&f| f == 0.0));
    assert!(log.in_contact.iter().all(|&c| c == 0.0));
    for (r, &t) in log.t.iter().enumerate() {
        let z = z0 + v0 * t - 0.5 * G * t * t;
        assert!((log.q[r] - z).abs() < 1e-12, "t = {t}: {} vs {z}", log.q[r]);
        assert!((log.qd[r] - (v0 - G * t)).abs() < 1e-12);
    }
    assert!(log.q.iter().all(|&z| z > 0.0));
}

/// With b_e = 0 and RK4 at a small step, a ball bouncing under gravity keeps its energy:
/// the log's kinetic + potential energy plus the spring's ½ k δ² (while in contact) never grows
/// by more than 10⁻⁶ of itself over six bounces (measured: 8·10⁻⁸, RK4's error at the force's
/// kink on touching), and between bounces it equals the start's.
#[test]
fn elastic_bounces_do_not_create_energy() {
    let (m, k) = (1.0, 1e4);
    let plant = falling_mass(m, G);
    let options = SimOptions {
        tf: 2.0,
        dt: 1e-5,
        log_every: 10,
        surfaces: vec![floor(k, 0.0)],
        ..SimOptions::default()
    };
    let log = passive(&plant, &[0.1], &[0.0], options);
    let e0 = log.energy[0];
    let total = |r: usize| {
        let depth = (-log.q[r]).max(0.0);
        log.energy[r] + 0.5 * k * depth * depth
    };
    let worst = (0..log.len()).map(|r| total(r) - e0).fold(f64::MIN, f64::max);
    let bounces = log
        .in_contact
        .windows(2)
        .filter(|w| w[0] == 0.0 && w[1] == 1.0)
        .count();
    eprintln!("elastic bounces: {bounces}, E0 = {e0:.6} J, largest gain {worst:.3e} J");
    assert!(bounces >= 3, "{bounces} bounces");
    assert!(worst < 1e-6 * e0, "energy grew by {worst:.3e} J");
    let free_loss = (0..log.len())
        .filter(|&r| log.in_contact[r] == 0.0)
        .map(|r| (log.energy[r] - e0).abs())
        .fold(0.0, f64::max);
    assert!(
        free_loss < 1e-6 * e0,
        "energy in flight differs by {free_loss:.3e} J"
    );
}

/// A PP arm: joint 1 slides along world x carrying link 1 (m₁) and joint 2, which slides along
/// world z carrying link 2 (m₂) and the tool, resting on the floor at its static penetration
/// δ = m₂ g / k (so the normal force stays m₂ g).
fn sliding_pair(m1: f64, m2: f64) -> Model {
    let along_x = Pose::from_parts(
        Translation3::identity(),
        Rotation3::from_euler_angles(0.0, FRAC_PI_2, 0.0),
    );
    let back_to_z = along_x.inverse();
    ModelBuilder::new("pp")
        .joint(
            slide("x", None, along_x),
            Inertial::point_mass(m1, Vector3::zeros()),
        )
        .joint(
            slide("z", Some(0), back_to_z),
            Inertial::point_mass(m2, Vector3::zeros()),
        )
        .gravity(Vector3::new(0.0, 0.0, -G))
        .build()
        .unwrap()
}

/// Coulomb friction decelerates the slide at a = μ N / (m₁ + m₂) with N = m₂ g (μ g when all
/// the mass rides on the floor): v(t) = v₀ − a t until it stops (the smooth law's v_ε = 10⁻⁴
/// m/s costs a relative (v_ε / v)² / 2 of the force). Viscous friction alone gives
/// v(t) = v₀ e^(−b_t t / (m₁ + m₂)).
#[test]
fn friction_decelerates_as_coulomb_and_viscous_laws_predict() {
    let (m1, m2, k, v0) = (0.5, 1.5, 1e5, 1.0);
    let plant = sliding_pair(m1, m2);
    let depth = m2 * G / k;
    let critical = 2.0 * (k * m2).sqrt();
    let run = |mu: f64, viscous: f64, tf: f64| {
        let table = floor(k, critical).with_friction(mu, viscous).unwrap();
        let options = SimOptions {
            tf,
            dt: 1e-4,
            surfaces: vec![table],
            ..SimOptions::default()
        };
        passive(&plant, &[0.0, -depth], &[v0, 0.0], options)
    };
    let mu = 0.3;
    let a = mu * m2 * G / (m1 + m2);
    let t_stop = v0 / a;
    let log = run(mu, 0.0, 0.9 * t_stop);
    let mut worst: f64 = 0.0;
    for (r, &t) in log.t.iter().enumerate() {
        worst = worst.max((log.qd[2 * r] - (v0 - a * t)).abs());
        assert_eq!(log.in_contact[r], 1.0);
    }
    eprintln!("Coulomb: a = {a:.4} m/s², largest |v − (v0 − a t)| = {worst:.2e} m/s");
    assert!(worst < 1e-5, "Coulomb slide off by {worst:.3e} m/s");

    let bt = 3.0;
    let log = run(0.0, bt, 1.0);
    let mut worst: f64 = 0.0;
    for (r, &t) in log.t.iter().enumerate() {
        let v = v0 * (-bt * t / (m1 + m2)).exp();
        worst = worst.max((log.qd[2 * r] / v - 1.0).abs());
    }
    eprintln!("viscous: largest relative |v / v_exact − 1| = {worst:.2e}");
    assert!(worst < 1e-8, "viscous decay off by {worst:.3e}");
}

/// Two revolute joints with a fixed frame "pad" between them (mid-chain, off the shoulder's
/// axis, on the elbow's) and the tool 0.3 m beyond the elbow.
const PADDED: &str = r#"<robot name="padded">
  <link name="base"/>
  <link name="upper"><inertial><mass value="2"/><origin xyz="0.2 0 0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="pad"/>
  <link name="lower"><inertial><mass value="1"/><origin xyz="0.15 0 0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/></joint>
  <joint name="mount" type="fixed"><parent link="upper"/><child link="pad"/>
    <origin xyz="0.4 0.05 -0.1" rpy="0.3 0 0.2"/></joint>
  <joint name="elbow" type="continuous"><parent link="pad"/><child link="lower"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/></joint>
  <link name="tip"/>
  <joint name="flange" type="fixed"><parent link="lower"/><child link="tip"/>
    <origin xyz="0.3 0 0"/></joint>
</robot>"#;

/// A contact at the named frame "pad": the joint torques it produces (read back as
/// τ_c = M q̈ + V + G from the logged q̈ of a passive arm at rest) equal Jₚᵀ f, with f = k δ n
/// from the frame's pose and Jₚ by central differences of `frame_pose`, and the elbow (after
/// the pad) feels nothing.
#[test]
fn contact_at_a_named_frame_gives_jacobian_transpose_torques() {
    let plant = Model::from_urdf_str(PADDED, None, Some("tip")).unwrap();
    let pad = plant.frames().iter().position(|f| f.name == "pad").unwrap();
    let q = [0.7, -0.4];
    let mut data = Data::new(&plant);
    let p = frame_pose(&plant, &mut data, &q, pad).unwrap().translation.vector;
    forward_kinematics(&plant, &mut data, &q).unwrap();
    let towards_tool = (data.tool_pose.translation.vector - p).normalize();
    // Tilted off the pad-to-tool line, with the tool still well in front of the plane.
    let normal = (towards_tool + Vector3::new(0.3, -0.2, 0.4)).normalize();
    let (k, depth) = (5e3, 0.004);
    let wall = Plane::new(p + depth * normal, normal, k, 10.0).unwrap();
    let options = SimOptions {
        tf: 1e-4,
        dt: 1e-4,
        surfaces: vec![wall],
        contact_points: vec![ContactPoint::Frame(pad), ContactPoint::Tool],
        ..SimOptions::default()
    };
    let log = passive(&plant, &q, &[0.0, 0.0], options);
    assert_eq!(
        (log.in_contact[0], log.in_contact[1]),
        (1.0, 0.0),
        "only the pad touches"
    );
    let f_on_arm = k * depth * normal;
    let logged = Vector3::new(log.contact_force[0], log.contact_force[1], log.contact_force[2]);
    assert!((logged + f_on_arm).norm() < 1e-9, "{logged} vs −{f_on_arm}");

    let h = 1e-6;
    let mut expected = [0.0; 2];
    for (j, tau) in expected.iter_mut().enumerate() {
        let (mut plus, mut minus) = (q, q);
        plus[j] += h;
        minus[j] -= h;
        let column = (frame_pose(&plant, &mut data, &plus, pad)
            .unwrap()
            .translation
            .vector
            - frame_pose(&plant, &mut data, &minus, pad)
                .unwrap()
                .translation
                .vector)
            / (2.0 * h);
        *tau = column.dot(&f_on_arm); // τ = Jₚᵀ f
    }
    let mut ws = DynamicsWorkspace::new(&plant);
    let qdd = log.row(&log.qdd, 0);
    let tau_c = inverse_dynamics(&plant, &mut ws, &q, &[0.0, 0.0], qdd, &DynamicsOptions::default()).unwrap();
    eprintln!(
        "pad contact torques {:?}, Jₚᵀ f by finite differences {expected:?}",
        tau_c.as_slice()
    );
    for j in 0..2 {
        assert!(
            (tau_c[j] - expected[j]).abs() < 1e-6 * f_on_arm.norm(),
            "joint {j}"
        );
    }
    assert!(
        expected[0].abs() > 1.0 && expected[1].abs() < 1e-9,
        "the pad sits before the elbow"
    );
}

/// A test controller that reads the wrench (and commands nothing).
#[derive(Clone)]
struct WrenchReader;

impl Controller for WrenchReader {
    fn name(&self) -> &'static str {
        "test-wrench-reader"
    }
    fn check(&self, _: &Model) -> Result<()> {
        Ok(())
    }
    fn torque(
        &mut self,
        _: f64,
        _: &Sensed<'_>,
        _: &Reference,
        _: &[f64],
        tau: &mut [f64],
        _: &mut [f64],
    ) -> Result<()> {
        tau.fill(0.0);
        Ok(())
    }
    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
    fn reads_wrench(&self) -> bool {
        true
    }
}

/// The sensor's input stepping at t = 0 (a constant tool-wrench disturbance F on the tool, so
/// the tool's wrench on the environment is −F): the reading is −F (1 − e^(−2π f_c t)), at the
/// control instants in digital mode (exact discretisation) and at every step in continuous
/// mode (RK4 on the filter's state, error O(dt⁴)).
#[test]
fn wrench_filter_step_response_is_first_order() {
    let plant = falling_mass(1.0, 0.0);
    let fc = 8.0;
    let push = Vector6::new(0.0, 0.0, 4.0, 0.5, 0.0, 0.0);
    let base = SimOptions {
        tf: 0.2,
        dt: 1e-4,
        wrench_sensor: Some(WrenchSensor::new(Vector6::zeros(), Some(fc)).unwrap()),
        disturbances: vec![Disturbance::ToolWrench {
            value: push,
            kind: DisturbanceKind::Constant,
        }],
        ..SimOptions::default()
    };
    for control_dt in [None, Some(1e-3)] {
        let options = SimOptions {
            control_dt,
            ..base.clone()
        };
        let log = simulate(
            &plant,
            &mut WrenchReader,
            &ReferenceSource::Setpoint(dv(&[0.0])),
            &options,
        )
        .unwrap();
        let mut worst: f64 = 0.0;
        for (r, &t) in log.t.iter().enumerate() {
            // digital: the reading held since the last control instant t_k = ⌊t / T⌋ T
            let t_k = control_dt.map_or(t, |period| (t / period + 1e-9).floor() * period);
            let expected = -push * (1.0 - (-TAU * fc * t_k).exp());
            let y = Vector6::from_column_slice(log.row(&log.wrench, r));
            worst = worst.max((y - expected).norm());
        }
        eprintln!("filter step response, control_dt {control_dt:?}: largest error {worst:.2e} N");
        assert!(worst < 1e-9, "control_dt {control_dt:?}: off by {worst:.3e}");
    }
}

/// Standard deviation of the samples `x`.
fn std_dev(x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

/// The noise is as set (seeded): unfiltered, the readings' standard deviation is σ (digital at
/// every control instant and continuous at every step); through the digital filter with gain
/// g = 1 − e^(−2π f_c T) the reading is an AR(1) process of stationary standard deviation
/// σ √(g / (2 − g)). 20 000 samples: the estimates are within ~1.5 % (3 standard errors).
#[test]
fn wrench_noise_has_the_set_standard_deviation() {
    let plant = falling_mass(1.0, 0.0);
    let sigma = Vector6::new(0.5, 1.0, 2.0, 0.05, 0.1, 0.2);
    let (dt, steps) = (1e-4, 20_000);
    let run = |cutoff: Option<f64>, control_dt: Option<f64>| {
        let options = SimOptions {
            tf: dt * steps as f64,
            dt,
            control_dt,
            seed: 11,
            wrench_sensor: Some(WrenchSensor::new(sigma, cutoff).unwrap()),
            ..SimOptions::default()
        };
        simulate(
            &plant,
            &mut WrenchReader,
            &ReferenceSource::Setpoint(dv(&[0.0])),
            &options,
        )
        .unwrap()
    };
    let fc = 50.0;
    let g = 1.0 - (-TAU * fc * dt).exp();
    let cases = [
        (None, None, 1.0, "continuous, unfiltered"),
        (None, Some(dt), 1.0, "digital, unfiltered"),
        (Some(fc), Some(dt), (g / (2.0 - g)).sqrt(), "digital, filtered"),
    ];
    for (cutoff, control_dt, factor, what) in cases {
        let log = run(cutoff, control_dt);
        let skip = 2000; // the filter's transient (40 time constants for the filtered case)
        for c in 0..6 {
            let samples: Vec<f64> = (skip..log.len()).map(|r| log.wrench[6 * r + c]).collect();
            let expected = sigma[c] * factor;
            let measured = std_dev(&samples);
            assert!(
                (measured / expected - 1.0).abs() < 0.03,
                "{what}, component {c}: std {measured:.4} vs {expected:.4}"
            );
        }
    }
}

/// A planar 2R arm (gravity along its joint axes, so no gravity torque) pushed by a constant
/// τ = Jᵀ(q₀) [F; 0] into a wall with viscous friction settles (the slide along the wall is
/// its slowest mode: |q̇| ≈ 10⁻⁵ after 3 s); at rest the joints balance the contact alone, so
/// the sensed force f (filter settled, no noise) satisfies τ = Jᵀ [f; 0] with the Jacobian at
/// the final q, in both control modes (to ~5·10⁻⁷ relative, the creep's M q̈ and filter lag).
#[test]
fn sensed_force_at_equilibrium_satisfies_statics() {
    let plant = zoo::planar_2r(1.0, 1.0).unwrap();
    let q0 = [0.3, 1.2];
    let mut data = Data::new(&plant);
    forward_kinematics(&plant, &mut data, &q0).unwrap();
    let tip = data.tool_pose.translation.vector;
    let mut j = Matrix6xX::zeros(2);
    jacobian(&plant, &mut data, &q0, ReferenceFrame::Aligned, &mut j).unwrap();
    let push = Vector6::new(-15.0, 0.0, 0.0, 0.0, 0.0, 0.0); // into a wall at −x of the tip
    let tau = j.transpose() * push;
    let wall = Plane::new(tip, Vector3::x(), 2e4, 200.0)
        .unwrap()
        .with_friction(0.0, 5.0)
        .unwrap();
    for control_dt in [None, Some(1e-3)] {
        let options = SimOptions {
            tf: 3.0,
            dt: 1e-4,
            control_dt,
            q0: Some(dv(&q0)),
            surfaces: vec![wall],
            wrench_sensor: Some(WrenchSensor::new(Vector6::zeros(), Some(30.0)).unwrap()),
            ..SimOptions::default()
        };
        let log = simulate(
            &plant,
            &mut Constant(vec![tau[0], tau[1]]),
            &ReferenceSource::Setpoint(dv(&q0)),
            &options,
        )
        .unwrap();
        let last = log.len() - 1;
        let q = log.row(&log.q, last);
        let qd_end = log.row(&log.qd, last);
        assert!(qd_end.iter().all(|v| v.abs() < 2e-5), "at rest: q̇ = {qd_end:?}");
        let f = Vector6::from_column_slice(log.row(&log.wrench, last));
        jacobian(&plant, &mut data, q, ReferenceFrame::Aligned, &mut j).unwrap();
        let statics = j.transpose() * Vector6::new(f[0], f[1], f[2], 0.0, 0.0, 0.0);
        eprintln!(
            "control_dt {control_dt:?}: sensed f = {:?}, Jᵀf = {:?}, τ = {:?}",
            &f.as_slice()[..3],
            statics.as_slice(),
            tau.as_slice()
        );
        for k in 0..2 {
            assert!(
                (statics[k] - tau[k]).abs() < 2e-6 * tau.norm(),
                "joint {k}: {} vs {}",
                statics[k],
                tau[k]
            );
        }
        assert!(
            f.fixed_rows::<3>(3).norm() == 0.0,
            "a point contact carries no moment"
        );
    }
}

/// Bad contact input is an error naming what to fix.
#[test]
fn bad_contact_input_is_a_clear_error() {
    let plant = falling_mass(1.0, G);
    let good = floor(1e4, 10.0);
    let try_run = |options: SimOptions, controller: &mut dyn Controller| {
        simulate(
            &plant,
            controller,
            &ReferenceSource::Setpoint(dv(&[0.1])),
            &options,
        )
        .unwrap_err()
        .to_string()
    };
    let with_second = |plane: Plane| SimOptions {
        surfaces: vec![good, plane],
        ..SimOptions::default()
    };
    let cases = [
        (
            Plane {
                normal: Vector3::zeros(),
                ..good
            },
            "normal is zero",
        ),
        (
            Plane {
                normal: Vector3::new(0.0, 0.0, 2.0),
                ..good
            },
            "unit vector",
        ),
        (
            Plane {
                stiffness: 0.0,
                ..good
            },
            "stiffness",
        ),
        (
            Plane {
                stiffness: -5.0,
                ..good
            },
            "stiffness",
        ),
        (
            Plane {
                damping: -1.0,
                ..good
            },
            "damping",
        ),
        (
            Plane {
                friction: f64::NAN,
                ..good
            },
            "friction",
        ),
        (
            Plane {
                point: Vector3::new(f64::NAN, 0.0, 0.0),
                ..good
            },
            "point",
        ),
        (
            Plane {
                normal: Vector3::new(0.0, f64::NAN, 1.0),
                ..good
            },
            "normal",
        ),
        (
            Plane {
                viscous: f64::INFINITY,
                ..good
            },
            "viscous",
        ),
    ];
    for (plane, what) in cases {
        let err = try_run(with_second(plane), &mut Constant(vec![0.0]));
        assert!(err.contains("surfaces[1]") && err.contains(what), "{what}: {err}");
    }
    assert!(Plane::new(Vector3::zeros(), Vector3::zeros(), 1e4, 0.0).is_err());
    assert!(Plane::new(Vector3::zeros(), Vector3::z(), 0.0, 0.0).is_err());
    assert!(Plane::new(Vector3::zeros(), Vector3::z(), f64::NAN, 0.0).is_err());
    assert!(good.with_friction(f64::NAN, 0.0).is_err());

    let err = try_run(
        SimOptions {
            contact_points: vec![ContactPoint::Frame(3)],
            ..SimOptions::default()
        },
        &mut Constant(vec![0.0]),
    );
    assert!(
        err.contains("contact_points") && err.contains("frame index 3"),
        "{err}"
    );

    let err = try_run(SimOptions::default(), &mut WrenchReader);
    assert!(
        err.contains("wrench_sensor") && err.contains("test-wrench-reader"),
        "{err}"
    );

    let noisy = WrenchSensor {
        noise: Vector6::repeat(f64::NAN),
        cutoff_hz: None,
    };
    let err = try_run(
        SimOptions {
            wrench_sensor: Some(noisy),
            ..SimOptions::default()
        },
        &mut WrenchReader,
    );
    assert!(err.contains("wrench_sensor") && err.contains("noise"), "{err}");
    let no_cutoff = WrenchSensor {
        noise: Vector6::zeros(),
        cutoff_hz: Some(0.0),
    };
    let err = try_run(
        SimOptions {
            wrench_sensor: Some(no_cutoff),
            ..SimOptions::default()
        },
        &mut WrenchReader,
    );
    assert!(err.contains("cutoff"), "{err}");
}
