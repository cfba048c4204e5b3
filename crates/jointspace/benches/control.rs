//! Criterion benchmarks of the control laws: one `torque` call of each joint-space law and
//! each Cartesian scheme on the Puma 560, and the Cartesian computed torque on the 7-DoF
//! KUKA iiwa 14 (with its null-space term).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use jointspace::control::*;
use jointspace::kinematics::forward_kinematics;
use jointspace::model::{Model, zoo};
use jointspace::{Data, Result};

/// A reference at rest away from the state the laws are asked at.
fn reference(model: &Model) -> Reference {
    let q_ref: Vec<f64> = (0..model.dof()).map(|i| 0.35 + 0.05 * i as f64).collect();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q_ref).unwrap();
    Reference::at_rest(&q_ref, data.tool_pose)
}

fn laws(model: &Model) -> Result<Vec<Box<dyn Controller>>> {
    let n = model.dof();
    let joint = JointGains::critical(n, 8.0)?;
    let cartesian = CartesianGains::critical(8.0)?;
    Ok(vec![
        Box::new(Pd::new(joint.clone())?),
        Box::new(Pid::new(
            joint.clone().with_integral(&vec![10.0; n], &vec![0.1; n])?,
        )?),
        Box::new(PdGravity::new(model.clone(), joint.clone())?),
        Box::new(ComputedTorque::new(model.clone(), joint.clone())?),
        Box::new(InverseJacobian::new(model.clone(), joint, [true; 6])?),
        Box::new(TransposeJacobian::new(model.clone(), cartesian)?),
        Box::new(CartesianComputedTorque::new(model.clone(), cartesian)?),
    ])
}

fn bench(c: &mut Criterion) {
    for model in [zoo::puma560().unwrap(), zoo::iiwa14().unwrap()] {
        let n = model.dof();
        let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
        let qd: Vec<f64> = (0..n).map(|i| -0.2 + 0.15 * i as f64).collect();
        let reference = reference(&model);
        let mut g = c.benchmark_group(format!("control/{}", model.name()));
        for mut law in laws(&model).unwrap() {
            let (z, mut zdot, mut tau) = (
                vec![0.0; law.state_len()],
                vec![0.0; law.state_len()],
                vec![0.0; n],
            );
            g.bench_function(law.name(), |b| {
                b.iter(|| {
                    law.torque(
                        0.0,
                        &Sensed::joints(black_box(&q), black_box(&qd)),
                        &reference,
                        &z,
                        &mut tau,
                        &mut zdot,
                    )
                    .map(|_| tau[0])
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
