//! The batch kernel's cost per lane beside std's scalar functions, on every instruction set
//! this CPU has: `cargo bench -p bekker-batch`.

use bekker_batch::{Compaction, Factors, Isa, Loading, LoadingSpec, RowLanes, SoilLanes, evaluate};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

const LANES: usize = 4096;

fn math(c: &mut Criterion) {
    let args: Vec<f64> = (0..LANES)
        .map(|i| -3.0 + 6.0 * i as f64 / LANES as f64)
        .collect();
    let positive: Vec<f64> = args.iter().map(|x| x.exp()).collect();
    let mut group = c.benchmark_group("math");
    group.throughput(Throughput::Elements(LANES as u64));
    let mut buffer = args.clone();
    group.bench_function("std exp", |b| {
        b.iter(|| {
            for (o, x) in buffer.iter_mut().zip(&args) {
                *o = black_box(*x).exp();
            }
        })
    });
    group.bench_function("std ln", |b| {
        b.iter(|| {
            for (o, x) in buffer.iter_mut().zip(&positive) {
                *o = black_box(*x).ln();
            }
        })
    });
    // ln then exp on the same values, which return to themselves (to within an ulp or two,
    // in the fast range of both): the functions' cost without a copy per iteration.
    let mut round_trip = positive.clone();
    group.bench_function("std ln then exp", |b| {
        b.iter(|| {
            for v in round_trip.iter_mut() {
                *v = black_box(*v).ln().exp();
            }
        })
    });
    for isa in Isa::all_available() {
        let id = BenchmarkId::new("ln then exp", format!("{isa:?}"));
        group.bench_with_input(id, &isa, |b, &isa| {
            b.iter(|| {
                bekker_batch::ln(isa, black_box(&mut round_trip));
                bekker_batch::exp(isa, black_box(&mut round_trip));
            })
        });
    }
    for isa in Isa::all_available() {
        group.bench_with_input(
            BenchmarkId::new("exp", format!("{isa:?}")),
            &isa,
            |b, &isa| {
                b.iter(|| {
                    buffer.copy_from_slice(&args);
                    bekker_batch::exp(isa, black_box(&mut buffer));
                })
            },
        );
        group.bench_with_input(
            BenchmarkId::new("ln", format!("{isa:?}")),
            &isa,
            |b, &isa| {
                b.iter(|| {
                    buffer.copy_from_slice(&positive);
                    bekker_batch::ln(isa, black_box(&mut buffer));
                })
            },
        );
    }
    group.finish();
}

fn rows(c: &mut Criterion) {
    // The spreadsheet's track over kφ × kc × n as the soil-axis sweep lays them out (n the
    // outer axis, so that a chunk of lanes shares it).
    let loading = Loading::new(LoadingSpec {
        width: 3.0,
        length: 25.0,
        count: 2,
        grouser_height: 2.0,
        weight: 900.0,
        slope_deg: 0.0,
        internal_resistance: None,
        compaction: Compaction::Spreadsheet,
        kinematics: Some(Factors {
            force: 0.95,
            mean: 0.85,
            janosi: Some(0.7),
        }),
    })
    .expect("valid loading");
    let kphi: Vec<f64> = (0..LANES)
        .map(|i| 0.5 + 9.5 * (i % 64) as f64 / 63.0)
        .collect();
    let kc: Vec<f64> = (0..LANES)
        .map(|i| 1.0 + 39.0 * (i / 64) as f64 / 63.0)
        .collect();
    let n = vec![0.9; LANES];
    let cohesion = vec![0.2; LANES];
    let phi = vec![30.0; LANES];
    let soils = SoilLanes {
        cohesion: &cohesion,
        friction_angle_deg: &phi,
        kc: &kc,
        kphi: &kphi,
        n: &n,
        cone_depth: 1.0,
        cone_terms: None,
        factors: None,
    };
    let mut out = RowLanes::default();
    let mut group = c.benchmark_group("rows");
    group.throughput(Throughput::Elements(LANES as u64));
    for isa in Isa::all_available() {
        group.bench_with_input(
            BenchmarkId::new("soil lanes", format!("{isa:?}")),
            &isa,
            |b, &isa| {
                b.iter(|| evaluate(isa, &loading, black_box(&soils), &mut out).expect("valid"))
            },
        );
    }
    group.finish();
}

criterion_group!(benches, math, rows);
criterion_main!(benches);
