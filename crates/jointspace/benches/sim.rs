//! Criterion benchmark of the closed-loop simulator: steps per second of a 7-DoF arm (the
//! Franka Panda from the zoo) under exact computed torque (a bench-local controller: inverse
//! dynamics with friction and armature), RK4, control_dt = dt, following a quintic; and the
//! same arm under hybrid position/force control pressing a plane (k_e = 1e4 N/m) while it
//! strokes along it (a Cartesian line, so inverse kinematics at every control instant).

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use jointspace::control::{
    ConstraintFrame, Controller, HybridGains, HybridPositionForce, Reference, Sensed, TaskConstraints,
};
use jointspace::drives::WrenchSensor;
use jointspace::dynamics::{DynamicsOptions, DynamicsWorkspace, inverse_dynamics};
use jointspace::kinematics::forward_kinematics;
use jointspace::model::zoo;
use jointspace::sim::{Plane, ReferenceSource, SimOptions, WrenchProfile, simulate};
use jointspace::spatial::transl;
use jointspace::trajectory::{CartesianPath, Orientation, TimeScaling, quintic};
use jointspace::{Data, Model, Result};
use nalgebra::{Vector3, Vector6};

/// τ = inverse_dynamics(q, q̇, q̈_d + kv ė + kp e) with the plant's own model.
struct ComputedTorque {
    model: Model,
    ws: DynamicsWorkspace,
    qdd: Vec<f64>,
}

impl Controller for ComputedTorque {
    fn name(&self) -> &'static str {
        "bench-computed-torque"
    }
    fn check(&self, _: &Model) -> Result<()> {
        Ok(())
    }
    fn torque(
        &mut self,
        _: f64,
        sensed: &Sensed<'_>,
        r: &Reference,
        _: &[f64],
        tau: &mut [f64],
        _: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        for j in 0..q.len() {
            self.qdd[j] = r.qdd[j] + 20.0 * (r.qd[j] - qd[j]) + 100.0 * (r.q[j] - q[j]);
        }
        let options = DynamicsOptions {
            friction: true,
            armature: true,
            ..DynamicsOptions::default()
        };
        tau.copy_from_slice(
            inverse_dynamics(&self.model, &mut self.ws, q, qd, &self.qdd, &options)?.as_slice(),
        );
        Ok(())
    }
    /// A joint-space law, as the library's own `ComputedTorque` says: the simulator then
    /// skips the reference's tool pose and twist (FK and J̇q̇ at every control instant), which
    /// this bench used to pay for (≈ 9.7 k of 60.5 k instructions a step, callgrind).
    fn reads_tool_reference(&self) -> bool {
        false
    }
    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(ComputedTorque {
            model: self.model.clone(),
            ws: DynamicsWorkspace::new(&self.model),
            qdd: self.qdd.clone(),
        })
    }
}

fn bench(c: &mut Criterion) {
    let plant = zoo::panda().unwrap();
    let n = plant.dof();
    let q0 = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];
    let qf: Vec<f64> = q0.iter().map(|q| q + 0.3).collect();
    let reference = ReferenceSource::Joint(quintic(&q0[..n], &qf[..n], 1.0, None, None, None, None).unwrap());
    let steps = 200;
    let dt = 1e-3;
    let options = SimOptions {
        tf: steps as f64 * dt,
        dt,
        control_dt: Some(dt),
        log_every: steps,
        ..SimOptions::default()
    };
    let mut controller = ComputedTorque {
        model: plant.clone(),
        ws: DynamicsWorkspace::new(&plant),
        qdd: vec![0.0; n],
    };
    let mut group = c.benchmark_group("sim");
    group.throughput(Throughput::Elements(steps as u64));
    group.bench_function(
        format!("{}_computed_torque_rk4_{steps}_steps", plant.name()),
        |b| b.iter(|| simulate(black_box(&plant), &mut controller, &reference, &options).unwrap()),
    );
    let continuous = SimOptions {
        control_dt: None,
        ..options.clone()
    };
    group.bench_function(
        format!("{}_computed_torque_rk4_continuous_{steps}_steps", plant.name()),
        |b| b.iter(|| simulate(black_box(&plant), &mut controller, &reference, &continuous).unwrap()),
    );
    let mut data = Data::new(&plant);
    forward_kinematics(&plant, &mut data, &q0).unwrap();
    let start = data.tool_pose;
    let p = start.translation.vector; // {C}: world axes on the plane, z its normal
    let stroke = CartesianPath::line(
        &start,
        &(transl(0.0, 0.05, 0.0) * start),
        1.0,
        TimeScaling::Quintic,
        Orientation::AxisAngle,
    )
    .unwrap();
    let task = TaskConstraints::new(&[0, 1, 3, 4, 5], &[2]).unwrap();
    let gains = HybridGains::for_environment(30.0, 1e4, 3.0, 1.0, 0.0).unwrap();
    let mut hybrid = HybridPositionForce::new(
        plant.clone(),
        ConstraintFrame::Fixed(transl(p.x, p.y, p.z)),
        task,
        gains,
    )
    .unwrap();
    let contact = SimOptions {
        surfaces: vec![Plane::new(start.translation.vector, Vector3::z(), 1e4, 0.0).unwrap()],
        wrench_sensor: Some(WrenchSensor::new(Vector6::repeat(0.05), Some(200.0)).unwrap()),
        wrench_reference: WrenchProfile::constant(Vector6::new(0.0, 0.0, -10.0, 0.0, 0.0, 0.0)),
        q0: Some(nalgebra::DVector::from_column_slice(&q0)),
        ..options.clone()
    };
    let stroke = ReferenceSource::Cartesian(stroke);
    group.bench_function(
        format!("{}_hybrid_in_contact_rk4_{steps}_steps", plant.name()),
        |b| b.iter(|| simulate(black_box(&plant), &mut hybrid, &stroke, &contact).unwrap()),
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
