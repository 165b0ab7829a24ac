//! Speed of the kernels, of one report and of the batch (sweep) path, and the floor: the
//! transcendental calls one configuration evaluated on its own makes. `cargo bench -p
//! bekker-report`.

use std::hint::black_box;
use std::sync::atomic::AtomicU64;

use bekker_report::{Scenario, evaluate};
use bekker_shear::{ShearCurve, Slip};
use bekker_soil::{Bevameter, Contact};
use bekker_study::{Axis, Sweep};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn kernels(c: &mut Criterion) {
    let curve = ShearCurve::new(0.3, 2.0).unwrap();
    let slip = Slip::new(0.2).unwrap();
    c.bench_function("shear/tractive_force", |b| {
        b.iter(|| curve.tractive_force(black_box(3.6641), slip, black_box(9.0)))
    });
    c.bench_function("shear/tractive_effort (closed form)", |b| {
        b.iter(|| curve.tractive_effort(black_box(3.6641), slip, black_box(25.0)))
    });
    c.bench_function("shear/tractive_effort (quadrature)", |b| {
        b.iter(|| {
            curve.tractive_effort_by_quadrature(black_box(3.6641), slip, black_box(25.0), 1e-10)
        })
    });
    let bevameter = Bevameter::new(20.0, 3.0, 0.9).unwrap();
    c.bench_function("soil/sinkage", |b| {
        b.iter(|| bevameter.sinkage(black_box(6.0), black_box(3.0)))
    });
    c.bench_function("soil/compaction_resistance", |b| {
        b.iter(|| {
            bevameter.compaction_resistance(black_box(900.0), black_box(3.0), black_box(25.0))
        })
    });
    let soil = Scenario::spreadsheet().unwrap().soil;
    let track = Contact::new(3.0, 25.0, 2, 900.0).unwrap();
    c.bench_function("soil/grouser_thrust", |b| {
        b.iter(|| soil.grouser_thrust(black_box(&track), black_box(2.0)))
    });
    let scenario = Scenario::spreadsheet().unwrap();
    c.bench_function("report/evaluate (golden, 2 vehicles, all rows)", |b| {
        b.iter(|| evaluate(black_box(&scenario)))
    });
}

fn batch(c: &mut Criterion) {
    let scenario = Scenario::spreadsheet().unwrap();
    // Workload W's axes, shrunk to 10^4 combinations (2·10^4 configurations).
    let axes: Vec<Axis> = [
        "vehicle.weight=200..2000:10",
        "operating.slip=0.01..1:10",
        "soil.kphi=0.5..10:10",
        "vehicle.length=10..30:10",
    ]
    .iter()
    .map(|s| Axis::parse(s).unwrap())
    .collect();
    let sweep = Sweep::new(scenario, axes, false).unwrap();
    // One thread, its pool built once (not part of what is measured).
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut group = c.benchmark_group("batch");
    group.throughput(Throughput::Elements(sweep.configs()));
    group.sample_size(20);
    group.bench_function("sweep, 1 thread, no output", |b| {
        b.iter(|| sweep.run::<()>(Some(&one), None, &AtomicU64::new(0)))
    });
    group.finish();
    // A slice of W at its own resolution: 100 weights × 100 slips × 10 lengths at one kφ
    // (2·10^5 configurations), where the weight's segments are W's.
    let axes: Vec<Axis> = [
        "vehicle.weight=200..2000:100",
        "operating.slip=0.01..1:100",
        "vehicle.length=10..30:10",
    ]
    .iter()
    .map(|s| Axis::parse(s).unwrap())
    .collect();
    let sweep = Sweep::new(Scenario::spreadsheet().unwrap(), axes, false).unwrap();
    let mut group = c.benchmark_group("batch");
    group.throughput(Throughput::Elements(sweep.configs()));
    group.sample_size(20);
    group.bench_function("W slice, 1 thread, no output", |b| {
        b.iter(|| sweep.run::<()>(Some(&one), None, &AtomicU64::new(0)))
    });
    group.finish();
}

fn floor(c: &mut Criterion) {
    // The transcendental calls of one configuration on the batch path: tractive force
    // (exp, expm1), tractive effort (2 expm1), sinkage (2 ln, exp), compaction (3 ln, exp),
    // grouser thrust (atan2) and Janosi (expm1): 13 calls.
    let mut group = c.benchmark_group("floor");
    group.throughput(Throughput::Elements(1));
    group.bench_function("13 calls of one configuration", |b| {
        b.iter(|| {
            let x = black_box(0.37f64);
            let y = black_box(1.9f64);
            x.exp()
                + x.exp_m1()
                + (-x).exp_m1()
                + (x * y).exp_m1()
                + y.ln()
                + (y + x).ln()
                + (x * y).exp()
                + (y * 2.0).ln()
                + (y * 3.0).ln()
                + (y * 4.0).ln()
                + (x * 0.5).exp()
                + y.atan2(x)
                + (-x * y).exp_m1()
        })
    });
    // What an evaluation of one configuration on its own cannot avoid, whatever it hoists
    // out of the soil: the sinkage's and the compaction resistance's exp of a logarithm of
    // the load, and that logarithm. A sweep goes below it by computing each stage once per
    // distinct value of the axes it depends on (see `bekker_study::Sweep`).
    group.bench_function("irreducible: 1 ln + 2 exp", |b| {
        b.iter(|| {
            let y = black_box(1.9f64);
            let l = y.ln();
            (l * 1.11).exp() + (l * 2.11).exp()
        })
    });
    // What a configuration of the soil-axis sweep (kc and kφ the inner axes) cannot share with
    // its neighbours: the logarithms of kc/b + kφ and of kc + b·kφ, and the exponentials of the
    // sinkage and of the compaction resistance. NumPy evaluates each of these four vectorised.
    group.bench_function("soil-axis configuration: 2 ln + 2 exp", |b| {
        b.iter(|| {
            let kc = black_box(20.0f64);
            let kphi = black_box(3.0f64);
            let (width, inverse_n) = (black_box(3.0f64), black_box(1.0 / 0.9));
            let modulus = (kc / width + kphi).ln();
            let stiffness = (kc + width * kphi).ln();
            ((1.79 - modulus) * inverse_n).exp() + ((11.5 - stiffness) * inverse_n).exp()
        })
    });
    group.finish();
}

criterion_group!(benches, kernels, batch, floor);
criterion_main!(benches);
