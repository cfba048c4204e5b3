//! Numeric IK statistics on the 7-DoF zoo arms: success, time, iterations and restarts per
//! solve over random reachable targets, from random starts and from q = 0.
//! Run: cargo run --release -p jointspace --example ik_stats [targets]

use jointspace::ik::{self, IkOptions};
use jointspace::kinematics::forward_kinematics;
use jointspace::model::zoo;
use jointspace::Data;
use std::time::Instant;

fn main() {

    if std::env::var("CASE").is_ok() {
        let model = zoo::panda().unwrap();
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &[1.9393818901189506, 1.6789367516496592, 2.2801459437819367, -0.4857614277963309, 0.17768085385665744, 1.6710631122534447, -2.0254951013143394]).unwrap();
        let target = data.tool_pose;
        let mut q = vec![0.0; 7];
        let opts = IkOptions { max_restarts: 3, ..Default::default() };
        let r = ik::solve(&model, &mut data, &target, Some(&[0.0; 7]), &opts, &mut q).unwrap();
        println!("{r:?} {q:?}");
        return;
    }
    let targets: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let mut state = 12345u64;
    let mut uniform = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for model in [zoo::panda().unwrap(), zoo::iiwa14().unwrap()] {
        let n = model.dof();
        let mut data = Data::new(&model);
        let sample = |u: &mut dyn FnMut() -> f64| -> Vec<f64> { model.joints().iter().map(|j| j.limits.lower + (j.limits.upper - j.limits.lower) * u()).collect() };
        let cases: Vec<(Vec<f64>, Vec<f64>)> = (0..targets).map(|_| (sample(&mut uniform), sample(&mut uniform))).collect();
        for start in ["random", "zero", "near"] {
            let gain = std::env::var("GAIN").ok().and_then(|s| s.parse().ok()).unwrap_or(0.0);
            let opts = IkOptions { nullspace_gain: gain, ..Default::default() };
            let mut dist = 0.0;
            let (mut ok, mut iters, mut restarts, mut times) = (0, vec![], vec![], vec![]);
            let mut q = vec![0.0; n];
            for (qt, q0) in &cases {
                forward_kinematics(&model, &mut data, qt).unwrap();
                let target = data.tool_pose;
                let zero = vec![0.0; n];
                let near: Vec<f64> = qt.iter().zip(q0.iter()).enumerate().map(|(i, (a, b))| { let j = &model.joints()[i]; (a + 0.1 * (b - a) / (j.limits.upper - j.limits.lower)).clamp(j.limits.lower, j.limits.upper) }).collect();
                let q0 = if start == "random" { q0 } else if start == "near" { &near } else { &zero };
                let t0 = Instant::now();
                let r = ik::solve(&model, &mut data, &target, Some(q0), &opts, &mut q).unwrap();
                times.push(t0.elapsed().as_secs_f64() * 1e6);
                ok += r.success as usize;
                dist += q.iter().zip(q0.iter()).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
                if !r.success { eprintln!("FAIL {:?} from {:?}: {:?}", qt, q0, r); }
                iters.push(r.iterations);
                restarts.push(r.restarts);
            }
            times.sort_by(f64::total_cmp);
            let mean = |v: &[usize]| v.iter().sum::<usize>() as f64 / v.len() as f64;
            let tmean = times.iter().sum::<f64>() / times.len() as f64;
            println!("{:<8} {start:<7} success {:.1}%  median {:.1} µs  mean {:.1} µs  iterations {:.1} (max {})  restarts {:.2} (max {})  µs/iteration {:.2} mean ‖q−q0‖ {:.3}", model.name(), 100.0 * ok as f64 / targets as f64, times[targets / 2], tmean, mean(&iters), iters.iter().max().unwrap(), mean(&restarts), restarts.iter().max().unwrap(), tmean / mean(&iters), dist / targets as f64);
        }
    }
}

#[allow(dead_code)]
fn fk_time() {
    let model = zoo::panda().unwrap();
    let mut data = Data::new(&model);
    let q = [0.1, 0.2, 0.3, -1.0, 0.5, 1.0, 0.7];
    let t0 = Instant::now();
    for _ in 0..1_000_000 {
        forward_kinematics(&model, &mut data, std::hint::black_box(&q)).unwrap();
    }
    println!("fk {:.3} µs", t0.elapsed().as_secs_f64());
    let t0 = Instant::now();
    for _ in 0..1_000_000 {
        jointspace::kinematics::jacobian(&model, &mut data, std::hint::black_box(&q), jointspace::kinematics::ReferenceFrame::Aligned).unwrap();
    }
    println!("jacobian {:.3} µs", t0.elapsed().as_secs_f64());
}
