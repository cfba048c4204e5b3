//! Criterion benchmark of the closed-loop simulator: steps per second of a 7-DoF arm (the
//! Franka Panda from the zoo) under exact computed torque (a bench-local controller: inverse
//! dynamics with friction and armature), RK4, control_dt = dt, following a quintic.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use jointspace::control::{Controller, Reference, Sensed};
use jointspace::dynamics::{DynamicsOptions, DynamicsWorkspace, inverse_dynamics};
use jointspace::model::zoo;
use jointspace::sim::{ReferenceSource, SimOptions, simulate};
use jointspace::trajectory::quintic;
use jointspace::{Model, Result};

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
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
