//! `MeshModel::evaluate` at one instant for every stiffness source (simplified,
//! a 200-row CSV-style table, the analytical potential-energy table), with
//! Coulomb and Xu EHL friction.
//!
//! Run: `cargo bench --bench mesh_eval -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearnoise::config::ParamSet;
use gearnoise::excitation::stiffness::StiffnessTable;
use gearnoise::excitation::{MeshModel, StiffnessSource};
use gearnoise::gear::rpm_to_rad_per_s;

/// The reference model with `friction.model` and `mesh.stiffness.model` set.
fn model(friction: &str, stiffness: &str) -> MeshModel {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set(&format!("friction.model={friction}"))
        .expect("valid friction model");
    p.apply_set(&format!("mesh.stiffness.model={stiffness}"))
        .expect("valid stiffness model");
    MeshModel::from_params(&p.typed()).expect("reference model")
}

/// The same model with its simplified stiffness sampled into a 200-row table.
fn with_table(simplified: &MeshModel) -> MeshModel {
    let pair = &simplified.pair;
    let rows = 200;
    let mut csv = String::from("roll_position,stiffness_n_per_m\n");
    for i in 0..rows {
        let u = pair.contact_ratio * i as f64 / (rows - 1) as f64;
        let k = simplified.stiffness.pair_stiffness(u, 22.6);
        csv.push_str(&format!("{u:?},{k:?}\n"));
    }
    let table = StiffnessTable::from_csv_text(&csv, pair, "bench").expect("sampled table");
    let mut m = simplified.clone();
    m.stiffness = StiffnessSource::Table(table);
    m
}

fn bench(c: &mut Criterion) {
    let omega = rpm_to_rad_per_s(4875.0);
    let mut group = c.benchmark_group("mesh_evaluate");
    for friction in ["coulomb", "xu_ehl"] {
        let simplified = model(friction, "simplified");
        let table = with_table(&simplified);
        let analytical = model(friction, "analytical");
        for (source, m) in [
            ("simplified", &simplified),
            ("table", &table),
            ("analytical", &analytical),
        ] {
            // A double-contact instant (both slots active).
            group.bench_function(format!("{source}/{friction}"), |b| {
                b.iter(|| black_box(m).evaluate(black_box(12.3), omega, 22.6))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
