//! Criterion benchmarks of the control laws: one `torque` call of each joint-space law, each
//! Cartesian scheme and each force-control law (hybrid, impedance, admittance) on the Puma 560
//! and on the 7-DoF KUKA iiwa 14 (with their null-space terms), and of the mass-spring force
//! laws on a 1-DoF slide.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use jointspace::control::*;
use jointspace::kinematics::forward_kinematics;
use jointspace::model::{Drive, Joint, JointKind, Limits, Model, ModelBuilder, zoo};
use jointspace::spatial::{Inertial, Pose};
use jointspace::{Data, Result};
use nalgebra::{Vector3, Vector6};

/// A reference at rest away from the state the laws are asked at.
fn reference(model: &Model) -> Reference {
    let q_ref: Vec<f64> = (0..model.dof()).map(|i| 0.35 + 0.05 * i as f64).collect();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q_ref).unwrap();
    Reference::at_rest(&q_ref, data.tool_pose)
}

fn laws(model: &Model) -> Result<Vec<(&'static str, Box<dyn Controller>)>> {
    let n = model.dof();
    let joint = JointGains::critical(n, 8.0)?;
    let cartesian = CartesianGains::critical(8.0)?;
    let task = TaskConstraints::new(&[0, 1, 3, 4, 5], &[2])?;
    let hybrid = HybridGains::for_environment(20.0, 1e4, 3.0, 1.0, 5.0)?;
    let (bd, kd) = (Vector6::repeat(50.0), Vector6::repeat(500.0));
    Ok(vec![
        ("pd", Box::new(Pd::new(joint.clone())?)),
        (
            "pid",
            Box::new(Pid::new(
                joint.clone().with_integral(&vec![10.0; n], &vec![0.1; n])?,
            )?),
        ),
        (
            "pd-gravity",
            Box::new(PdGravity::new(model.clone(), joint.clone())?),
        ),
        (
            "computed-torque",
            Box::new(ComputedTorque::new(model.clone(), joint.clone())?),
        ),
        (
            "inverse-jacobian",
            Box::new(InverseJacobian::new(model.clone(), joint, [true; 6])?),
        ),
        (
            "transpose-jacobian",
            Box::new(TransposeJacobian::new(model.clone(), cartesian)?),
        ),
        (
            "cartesian-computed-torque",
            Box::new(CartesianComputedTorque::new(model.clone(), cartesian)?),
        ),
        (
            "hybrid-position-force",
            Box::new(HybridPositionForce::new(
                model.clone(),
                ConstraintFrame::Tool,
                task,
                hybrid,
            )?),
        ),
        (
            "impedance-arm-inertia",
            Box::new(Impedance::new(model.clone(), bd, kd)?.with_posture(10.0, 2.0)?),
        ),
        (
            "impedance-given-inertia",
            Box::new(Impedance::new(model.clone(), bd, kd)?.with_inertia(Vector6::repeat(2.0))?),
        ),
        (
            "admittance",
            Box::new(Admittance::new(
                model.clone(),
                Vector6::repeat(2.0),
                bd,
                kd,
                cartesian,
            )?),
        ),
    ])
}

/// A 1-DoF prismatic slide of 2 kg, gravity off (the course's mass against a spring).
fn slide() -> Model {
    let joint = Joint {
        name: "slide".into(),
        kind: JointKind::Prismatic,
        parent: None,
        placement: Pose::identity(),
        link_frame: Pose::identity(),
        limits: Limits::default(),
        drive: Drive::default(),
    };
    ModelBuilder::new("slide")
        .joint(joint, Inertial::point_mass(2.0, Vector3::zeros()))
        .gravity(Vector3::zeros())
        .build()
        .unwrap()
}

/// One `torque` call of `law` at (q, q̇) with a sensed wrench.
fn bench_law(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    label: &str,
    law: &mut dyn Controller,
    (q, qd): (&[f64], &[f64]),
    reference: &Reference,
) {
    let wrench = Some(Vector6::new(1.0, -2.0, 5.0, 0.1, 0.0, -0.1));
    let (z, mut zdot, mut tau) = (
        vec![0.0; law.state_len()],
        vec![0.0; law.state_len()],
        vec![0.0; q.len()],
    );
    let sensed = Sensed { q, qd, wrench };
    law.torque(0.0, &sensed, reference, &z, &mut tau, &mut zdot)
        .unwrap();
    g.bench_function(label, |b| {
        b.iter(|| {
            law.torque(0.0, black_box(&sensed), reference, &z, &mut tau, &mut zdot)
                .map(|_| tau[0])
        })
    });
}

fn bench(c: &mut Criterion) {
    for model in [zoo::puma560().unwrap(), zoo::iiwa14().unwrap()] {
        let n = model.dof();
        let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
        let qd: Vec<f64> = (0..n).map(|i| -0.2 + 0.15 * i as f64).collect();
        let reference = reference(&model);
        let mut g = c.benchmark_group(format!("control/{}", model.name()));
        for (label, mut law) in laws(&model).unwrap() {
            bench_law(&mut g, label, law.as_mut(), (&q, &qd), &reference);
        }
        g.finish();
    }
    let arm = slide();
    let mut reference = Reference::at_rest(&[0.0], Pose::identity());
    reference.wrench.z = 5.0;
    let mut g = c.benchmark_group("control/slide");
    for (label, law) in [
        ("mass-spring-model", ForceLaw::Model),
        ("mass-spring-feedforward", ForceLaw::Feedforward),
        ("mass-spring-practical", ForceLaw::Practical),
    ] {
        let mut law = MassSpringForce::new(arm.clone(), law, 2.0, 1e3, 400.0, 28.0).unwrap();
        bench_law(&mut g, label, &mut law, (&[0.001], &[0.01]), &reference);
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
