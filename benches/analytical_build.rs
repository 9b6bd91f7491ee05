//! Build time of the analytical (potential-energy) stiffness table for the
//! reference gear (docs/model.md §3, source 3). Target: < 50 ms in release.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gearnoise::config::ParamSet;
use gearnoise::excitation::stiffness::{analytical_table, AnalyticalOptions};
use gearnoise::gear::GearPair;

fn analytical_build(c: &mut Criterion) {
    let pair = GearPair::from_params(&ParamSet::nasa_glenn().typed().gear).expect("reference pair");
    let options = AnalyticalOptions::default();
    c.bench_function("analytical_table nasa-glenn 201 positions", |b| {
        b.iter(|| analytical_table(black_box(&pair), black_box(&options)).expect("table"))
    });
}

criterion_group!(benches, analytical_build);
criterion_main!(benches);
