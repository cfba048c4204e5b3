//! Workspace sampling and dexterity maps: configurations per second on the Puma 560 and the
//! Panda, on one thread and on all of rayon's threads.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use jointspace::analysis::{MapRows, WorkspaceOptions, dexterity_map, reachable_workspace};
use jointspace::model::zoo;

fn bench(c: &mut Criterion) {
    let samples = 200_000;
    let options = WorkspaceOptions {
        samples,
        voxel: Some(0.05),
        ..Default::default()
    };
    let threads = rayon::current_num_threads();
    let pools = [(1, "1thread"), (threads, "all")].map(|(n, label)| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
        (
            pool,
            format!("{label}{}", if n > 1 { format!("({n})") } else { String::new() }),
        )
    });
    let mut group = c.benchmark_group("workspace");
    group.throughput(Throughput::Elements(samples as u64));
    for (name, model) in [
        ("puma560", zoo::puma560().unwrap()),
        ("panda", zoo::panda().unwrap()),
    ] {
        for (pool, label) in &pools {
            group.bench_function(format!("sample/{name}/{label}"), |b| {
                b.iter(|| pool.install(|| reachable_workspace(&model, black_box(&options)).unwrap()))
            });
        }
        let ws = reachable_workspace(&model, &options).unwrap();
        for (pool, label) in &pools {
            group.bench_function(format!("dexterity_map/{name}/{label}"), |b| {
                b.iter(|| pool.install(|| dexterity_map(&model, black_box(&ws), MapRows::Position).unwrap()))
            });
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
