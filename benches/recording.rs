//! MCAP recording throughput: 100,000 small messages (a 10 kHz counter topic) written to a
//! bag, then read back in order. The correctness of the same round trip at 500,000
//! messages is `tests/recording.rs` `half_a_million_small_messages_round_trip_in_order`.
//!
//! Run: `cargo bench --bench recording -- --warm-up-time 1 --measurement-time 5`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gearnoise::recording::{BagReader, BagWriter, WriterOptions};

#[path = "../tests/common/bags.rs"]
#[allow(dead_code)]
mod bags;

const N: u64 = 100_000;

fn write(dir: &std::path::Path) {
    let mut w = BagWriter::create(dir, WriterOptions::default()).expect("create");
    let id = w.add_topic(&bags::counter("/bench")).expect("topic");
    for seq in 0..N {
        let t = bags::T0 + seq * 100_000;
        w.write(id, t, t, &bags::payload(2, seq as u32, t))
            .expect("write");
    }
    w.finish().expect("finish");
}

fn recording(c: &mut Criterion) {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut g = c.benchmark_group("recording");
    g.sample_size(10).throughput(Throughput::Elements(N));
    let mut k = 0;
    g.bench_function("write_100k_small_messages", |b| {
        b.iter(|| {
            k += 1;
            write(&tmp.path().join(format!("w{k}")));
        })
    });
    let dir = tmp.path().join("read");
    write(&dir);
    g.bench_function("read_100k_small_messages", |b| {
        b.iter(|| {
            let r = BagReader::open(&dir).expect("open");
            black_box(
                r.messages()
                    .map(|m| m.expect("read").data.len())
                    .sum::<usize>(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, recording);
criterion_main!(benches);
