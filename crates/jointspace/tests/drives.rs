//! Motors, gears and sensors against the course's closed forms (Craig §9.9): the no-load speed
//! v/k_e and the stall torque k_m v/r_a of a simulated DC motor, the effective inertia
//! I + η² I_m, the exact current step against a fine integration of the circuit, encoder and
//! potentiometer resolution, and the model additions' validation.

mod common;

use common::{Constant, Rng};
use jointspace::control::{Controller, Reference, Sensed};
use jointspace::drives::{EncoderSide, Gaussian, Gear, SampleHold, Sensor};
use jointspace::dynamics::{DynamicsWorkspace, mass_matrix};
use jointspace::model::{DcMotor, Drive, Joint, JointKind, Limits, ModelBuilder, zoo};
use jointspace::sim::integrator::Rk4;
use jointspace::sim::{ReferenceSource, SimOptions, simulate};
use jointspace::spatial::{Inertial, Pose};
use jointspace::{Model, Result};
use nalgebra::{DVector, Matrix3, Vector3};

/// A 1-DoF rotor about z with moment of inertia `inertia` (kg·m²) about its axis, no gravity
/// torque, driven by `motor` through a gear of ratio `ratio`.
fn rotor(inertia: f64, motor: DcMotor, ratio: f64) -> Model {
    let joint = Joint {
        name: "rotor".into(),
        kind: JointKind::Revolute,
        parent: None,
        placement: Pose::identity(),
        link_frame: Pose::identity(),
        limits: Limits::default(),
        drive: Drive::default(),
    };
    let body = Inertial {
        mass: 1.0,
        com: Vector3::zeros(),
        inertia: Matrix3::from_diagonal(&Vector3::new(inertia, inertia, inertia)),
    };
    ModelBuilder::new("rotor")
        .joint(joint, body)
        .gravity(Vector3::zeros())
        .build()
        .unwrap()
        .with_drives(&[(motor, ratio)])
        .unwrap()
}

fn motor() -> DcMotor {
    DcMotor {
        km: 0.05,
        ke: 0.05,
        ra: 1.2,
        la: 1e-3,
        rotor_inertia: 1e-5,
        rotor_damping: 0.0,
        v_max: 24.0,
        i_max: 1e3,
        current_loop_bandwidth: 5000.0,
    }
}

fn run(plant: &Model, tau: f64, tf: f64, dt: f64) -> jointspace::sim::SimLog {
    let options = SimOptions {
        tf,
        dt,
        q0: Some(DVector::zeros(1)),
        log_every: 10,
        ..SimOptions::default()
    };
    simulate(
        plant,
        &mut Constant(vec![tau]),
        &ReferenceSource::Setpoint(DVector::zeros(1)),
        &options,
    )
    .unwrap()
}

/// Craig §9.9: a free rotor driven at full voltage runs up to the no-load speed v/k_e, where
/// the back EMF balances the supply and the current vanishes.
#[test]
fn free_rotor_reaches_the_no_load_speed() {
    for (ratio, la) in [(1.0, 1e-3), (-10.0, 1e-3), (5.0, 0.0), (5.0, 1e-6)] {
        let m = DcMotor { la, ..motor() };
        let plant = rotor(1e-4, m, ratio);
        // a torque far above what the voltage can give: the amplifier saturates at v_max
        let log = run(&plant, 1e3 * ratio.signum(), 2.0, 1e-4);
        let qd = *log.qd.last().unwrap();
        let expected = 24.0 / 0.05 / ratio.abs(); // v/k_e at the motor, / |η| at the joint
        assert!(
            (qd.abs() / expected - 1.0).abs() < 1e-6,
            "η = {ratio}, L = {la}: {qd} vs {expected}"
        );
        assert!((qd.abs() * ratio.abs() - m.no_load_speed(24.0)).abs() < 1e-3);
        assert!(
            log.current.last().unwrap().abs() < 1e-4,
            "no-load current {}",
            log.current.last().unwrap()
        );
        assert_eq!(log.voltage.last().unwrap().abs(), 24.0);
        assert!(log.notes.iter().any(|n| n.contains("v_max")), "{:?}", log.notes);
    }
}

/// Craig §9.9: a locked rotor (here an enormous load) at full voltage carries i = v/r_a and
/// gives the stall torque k_m v/r_a (η times that at the joint), also when L_a/r_a ≪ dt.
#[test]
fn locked_rotor_gives_the_stall_torque() {
    for la in [1e-3, 1e-7] {
        let m = DcMotor { la, ..motor() };
        let ratio = 20.0;
        let plant = rotor(1e12, m, ratio);
        let log = run(&plant, 1e4, 0.1, 1e-3);
        let tau = *log.tau.last().unwrap();
        let stall = 0.05 * 24.0 / 1.2;
        assert!(
            (tau / (ratio * stall) - 1.0).abs() < 1e-6,
            "L = {la}: τ = {tau}, η k_m v/r = {}",
            ratio * stall
        );
        assert!((tau / ratio - m.stall_torque(24.0)).abs() < 1e-6);
        assert!((log.current.last().unwrap() - 24.0 / 1.2).abs() < 1e-5);
    }
}

/// Craig §9.9: a geared motor's rotor adds η² I_m to the load: a torque τ accelerates the joint
/// at τ / (I + η² I_m), whether the current follows at once (L_a = 0) or after its loop's
/// transient (L_a > 0), and M's diagonal holds the effective inertia.
#[test]
fn geared_rotor_accelerates_with_the_effective_inertia() {
    let (inertia, ratio, tau) = (0.02, 30.0, 0.5);
    let effective = inertia + ratio * ratio * 1e-5; // I + η² I_m = 0.029 kg·m²
    for la in [0.0, 1e-4] {
        let plant = rotor(inertia, DcMotor { la, ..motor() }, ratio);
        let mut ws = DynamicsWorkspace::new(&plant);
        let m = mass_matrix(&plant, &mut ws, &[0.0], true).unwrap()[(0, 0)];
        assert!((m - effective).abs() < 1e-12, "M = {m}");
        let log = run(&plant, tau, 0.5, 1e-3);
        let qdd = *log.qdd.last().unwrap();
        assert!(
            (qdd / (tau / effective) - 1.0).abs() < 1e-9,
            "L = {la}: q̈ = {qdd}, τ/(I + η² I_m) = {}",
            tau / effective
        );
        if la == 0.0 {
            // q = ½ a t² exactly (a polynomial RK4 integrates without error)
            let t = *log.t.last().unwrap();
            assert!((log.q.last().unwrap() - 0.5 * tau / effective * t * t).abs() < 1e-9);
        }
    }
    let gear = Gear::new(ratio).unwrap();
    assert!((gear.effective_inertia(inertia, 1e-5) - effective).abs() < 1e-15);
    // the motor side sees I_m + I/η², the same system divided by η²
    assert!((gear.motor_side_inertia(inertia, 1e-5) * ratio * ratio - effective).abs() < 1e-12);
    assert!((gear.effective_damping(0.1, 1e-4) - (0.1 + 900.0 * 1e-4)).abs() < 1e-15);
    assert_eq!(gear.joint_torque(2.0), 60.0);
    assert_eq!(gear.joint_velocity(gear.motor_velocity(1.5)), 1.5);
}

/// The exact current step agrees with a fine RK4 integration of L di/dt = v − r i − k_e ω over
/// the same step (and stays stable for a step 10⁴ time constants long).
#[test]
fn current_step_is_the_circuit_solution() {
    let m = DcMotor {
        la: 2e-3,
        ra: 0.8,
        ..motor()
    };
    let (i0, v, omega) = (3.0, 12.0, 50.0);
    for h in [1e-4, 1e-3, 1e-2] {
        let mut rk4 = Rk4::new(1);
        let mut x = [i0];
        let steps = 10_000;
        for k in 0..steps {
            let dt = h / steps as f64;
            rk4.step(
                |_, x, d| {
                    d[0] = m.current_derivative(x[0], v, omega);
                    Ok(())
                },
                k as f64 * dt,
                &mut x,
                dt,
            )
            .unwrap();
        }
        assert!((m.step_current(i0, v, omega, h) - x[0]).abs() < 1e-10, "h = {h}");
    }
    let stiff = DcMotor { la: 1e-8, ..m };
    let i = stiff.step_current(i0, v, omega, 1e-3);
    assert!((i - (v - 0.05 * omega) / 0.8).abs() < 1e-12);
    assert_eq!(
        DcMotor { la: 0.0, ..m }.step_current(i0, v, omega, 1e-3),
        m.quasi_static_current(v, omega)
    );
}

/// An encoder's error is at most half a count, joint side and motor side (a count there is
/// 1/|η| of the joint's), and reaches nearly half a count (it does quantise).
#[test]
fn encoder_error_is_at_most_half_a_count() {
    let mut rng = Rng::new(21);
    let mut noise = Gaussian::new(0);
    for (side, eta) in [
        (EncoderSide::Joint, 1.0f64),
        (EncoderSide::Joint, 50.0),
        (EncoderSide::Motor, -37.0),
        (EncoderSide::Motor, 100.0),
    ] {
        let cpr = 2048;
        let sensor = Sensor::Encoder {
            counts_per_rev: cpr,
            side,
        };
        let count = std::f64::consts::TAU
            / cpr as f64
            / if side == EncoderSide::Motor {
                eta.abs()
            } else {
                1.0
            };
        let mut worst = 0.0f64;
        for _ in 0..20_000 {
            let q = rng.uniform(-4.0, 4.0);
            let sensed = sensor.sense_position(q, 0.0, eta, &mut noise).unwrap();
            worst = worst.max((sensed - q).abs());
        }
        assert!(
            worst <= 0.5 * count * (1.0 + 1e-9),
            "{side:?} η = {eta}: {worst} > half count {}",
            0.5 * count
        );
        assert!(
            worst > 0.49 * count,
            "{side:?}: worst error {worst} of a count {count}"
        );
    }
}

/// A noiseless potentiometer reads within half an ADC step (span / (2^bits − 1)); its noise has
/// the standard deviation given in volts, scaled to the angle range.
#[test]
fn potentiometer_quantises_and_adds_noise() {
    let (lo, hi, volts, bits) = (-2.0, 2.0, 5.0, 12);
    let quiet = Sensor::Potentiometer {
        range: (lo, hi),
        volts,
        adc_bits: bits,
        noise: 0.0,
    };
    let step = (hi - lo) / ((1u64 << bits) - 1) as f64;
    let mut rng = Rng::new(4);
    let mut noise = Gaussian::new(1);
    for _ in 0..5000 {
        let q = rng.uniform(lo, hi);
        let s = quiet.sense_position(q, 0.0, 1.0, &mut noise).unwrap();
        assert!((s - q).abs() <= 0.5 * step * (1.0 + 1e-9));
    }
    let sigma_v = 0.01;
    let noisy = Sensor::Potentiometer {
        range: (lo, hi),
        volts,
        adc_bits: 24,
        noise: sigma_v,
    };
    let samples: Vec<f64> = (0..20_000)
        .map(|_| noisy.sense_position(0.3, 0.0, 1.0, &mut noise).unwrap() - 0.3)
        .collect();
    let mean = samples.iter().sum::<f64>() / samples.len() as f64;
    let sd = (samples.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / samples.len() as f64).sqrt();
    let expected = sigma_v / volts * (hi - lo);
    assert!(
        mean.abs() < 0.05 * expected && (sd / expected - 1.0).abs() < 0.05,
        "mean {mean}, sd {sd} vs {expected}"
    );
    let tach = Sensor::Tachometer { noise: 0.0 };
    assert_eq!(tach.sense_velocity(1.25, &mut noise), Some(1.25));
    assert_eq!(tach.sense_position(1.0, 1.25, 1.0, &mut noise), None);
}

/// The hold returns the sample `delay` pushes earlier, the first one until then.
#[test]
fn sample_hold_delays_by_whole_samples() {
    let mut hold = SampleHold::new(2, 3);
    let out: Vec<f64> = (0..8).map(|k| hold.push(&[k as f64, -(k as f64)])[0]).collect();
    assert_eq!(out, vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0]);
    assert_eq!(hold.output(), &[4.0, -4.0]);
    let mut none = SampleHold::new(1, 0);
    assert_eq!(none.push(&[7.0]), &[7.0]);
}

/// The model additions reject what no drive or body has, naming the joint.
#[test]
fn model_additions_validate_their_inputs() {
    let arm = zoo::planar_2r(1.0, 1.0).unwrap();
    let m = motor();
    let err = |r: Result<Model>| r.unwrap_err().to_string();
    assert!(err(arm.clone().with_drives(&[(m, 10.0)])).contains("drives has length 1, expected 2"));
    assert!(err(arm.clone().with_drives(&[(m, 10.0), (m, 0.0)])).contains("joint 2"));
    assert!(
        err(arm
            .clone()
            .with_drives(&[(DcMotor { ra: 0.0, ..m }, 1.0), (m, 1.0)]))
        .contains("motor: ra")
    );
    assert!(
        err(arm
            .clone()
            .with_drives(&[(DcMotor { la: -1.0, ..m }, 1.0), (m, 1.0)]))
        .contains("la")
    );
    assert!(
        err(arm
            .clone()
            .with_drives(&[(DcMotor { v_max: f64::NAN, ..m }, 1.0), (m, 1.0)]))
        .contains("v_max")
    );
    assert!(err(arm.clone().with_payload(-1.0, Vector3::zeros(), Matrix3::zeros())).contains("payload"));
    assert!(
        err(arm.clone().with_payload(
            1.0,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 5.0))
        ))
        .contains("triangle")
    );
    assert!(err(arm.clone().with_scaled_masses(&[1.0, 2.0, 3.0])).contains("expected 1"));
    assert!(err(arm.clone().with_scaled_masses(&[f64::INFINITY])).contains("finite"));
    // a payload at the tool adds m to the tip link at the tool point and m d² about the base
    let loaded = arm
        .clone()
        .with_payload(3.0, Vector3::zeros(), Matrix3::zeros())
        .unwrap();
    let mut ws = DynamicsWorkspace::new(&loaded);
    let m_loaded = mass_matrix(&loaded, &mut ws, &[0.0, 0.0], false).unwrap()[(0, 0)];
    let m_plain = mass_matrix(&arm, &mut ws, &[0.0, 0.0], false).unwrap()[(0, 0)];
    assert!(
        (m_loaded - m_plain - 3.0 * 2.0 * 2.0).abs() < 1e-12,
        "{m_loaded} − {m_plain}"
    );
    // scaling every mass scales M
    let heavy = arm.clone().with_scaled_masses(&[2.5]).unwrap();
    let q = [0.3, -0.7];
    let (a, b) = (
        mass_matrix(&heavy, &mut ws, &q, false).unwrap().clone(),
        mass_matrix(&arm, &mut ws, &q, false).unwrap().clone(),
    );
    assert!((a - b * 2.5).abs().max() < 1e-12);
    // the drives set the armature and the motor
    let driven = arm.with_drives(&[(m, 10.0), (m, -5.0)]).unwrap();
    let d = &driven.joints()[1].drive;
    assert_eq!(
        (d.gear_ratio, d.rotor_inertia, d.motor),
        (-5.0, m.rotor_inertia, Some(m))
    );
    // a bad sensor is an error when the run starts
    let options = SimOptions {
        tf: 0.01,
        sensors: vec![
            Some(Sensor::Encoder {
                counts_per_rev: 0,
                side: EncoderSide::Motor,
            }),
            None,
        ],
        ..SimOptions::default()
    };
    let e = simulate(
        &driven,
        &mut Constant(vec![0.0, 0.0]),
        &ReferenceSource::Setpoint(DVector::zeros(2)),
        &options,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("counts_per_rev"), "{e}");
}

/// A digital loop reading a motor-side encoder sees the quantised angle.
#[test]
fn digital_encoder_feeds_the_controller_quantised_angles() {
    #[derive(Clone, Default)]
    struct Seen(std::sync::Arc<std::sync::Mutex<Vec<(f64, f64)>>>);
    impl Controller for Seen {
        fn name(&self) -> &'static str {
            "seen"
        }
        fn check(&self, _: &Model) -> Result<()> {
            Ok(())
        }
        fn torque(
            &mut self,
            _: f64,
            sensed: &Sensed<'_>,
            _: &Reference,
            _: &[f64],
            tau: &mut [f64],
            _: &mut [f64],
        ) -> Result<()> {
            self.0.lock().unwrap().push((sensed.q[0], sensed.qd[0]));
            tau[0] = 0.0;
            Ok(())
        }
        fn boxed_clone(&self) -> Box<dyn Controller> {
            Box::new(self.clone())
        }
    }
    let ratio = 8.0;
    let plant = rotor(1e-2, motor(), ratio);
    let cpr = 500;
    let options = SimOptions {
        tf: 0.1,
        dt: 1e-3,
        control_dt: Some(1e-3),
        q0: Some(DVector::zeros(1)),
        qd0: Some(DVector::from_element(1, 0.7)),
        sensors: vec![Some(Sensor::Encoder {
            counts_per_rev: cpr,
            side: EncoderSide::Motor,
        })],
        ..SimOptions::default()
    };
    let seen = Seen::default();
    let log = simulate(
        &plant,
        &mut seen.clone(),
        &ReferenceSource::Setpoint(DVector::zeros(1)),
        &options,
    )
    .unwrap();
    let count = std::f64::consts::TAU / (cpr as f64 * ratio);
    let calls = seen.0.lock().unwrap();
    for (k, &(q, qd)) in calls.iter().enumerate() {
        let true_q = log.q[k];
        assert!((q - true_q).abs() <= 0.5 * count + 1e-12);
        assert!(
            ((q / count).round() - q / count).abs() < 1e-9,
            "not a whole count: {}",
            q / count
        );
        if k > 0 {
            assert!((qd - (q - calls[k - 1].0) / 1e-3).abs() < 1e-9); // backward difference
        }
    }
}
