//! The cost of the authenticated wire format per frame: sealing (encode)
//! and checking + decoding (decode) one frame the size of a DLCS rule
//! message, and the tag alone over 72 (about a rule frame), 256 and 1024
//! bytes: the wire's HMAC-SHA-256 (pre-keyed, as the encoder and decoder
//! hold it) against a BLAKE3 keyed hash, in the same run.

use armyant_core::AgentId;
use armyant_transport::{Decoder, Encoder, SwarmKey, swarm_id};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hmac::{Hmac, Mac};
use sha2::Sha256;
use std::hint::black_box;

/// About the body of one DLCS best-rule broadcast: a condition, an action
/// and a strength.
fn body() -> (Vec<u8>, u16, f64) {
    ((0..40u8).collect(), 7, 12.5)
}

fn bench(c: &mut Criterion) {
    let key = SwarmKey::from_bytes([7; 32]);
    let swarm = swarm_id("bench");
    let mut g = c.benchmark_group("wire");
    let mut enc = Encoder::new(&key, swarm, AgentId(1), 1);
    let mut out = Vec::new();
    g.bench_function("encode_rule_frame", |b| {
        b.iter(|| {
            enc.encode_into(None, black_box(&body()), &mut out)
                .expect("encodes");
            black_box(out.len())
        })
    });
    // Fresh sequence numbers, so every decode is accepted.
    let frames: Vec<Vec<u8>> = (0..4096)
        .map(|_| enc.encode(None, &body()).expect("encodes"))
        .collect();
    g.bench_function("decode_rule_frame", |b| {
        b.iter_batched_ref(
            || Decoder::new(&key, swarm, AgentId(2)),
            |dec| {
                for f in &frames[..64] {
                    black_box(dec.decode::<(Vec<u8>, u16, f64)>(f).expect("accepted"));
                }
            },
            criterion::BatchSize::SmallInput,
        )
    });
    let hmac = <Hmac<Sha256> as Mac>::new_from_slice(&[7; 32]).expect("any key length");
    for len in [72usize, 256, 1024] {
        let data = vec![0xA5u8; len];
        g.throughput(Throughput::Bytes(len as u64));
        g.bench_with_input(BenchmarkId::new("tag_blake3", len), &data, |b, d| {
            b.iter(|| black_box(blake3::keyed_hash(&[7; 32], black_box(d))))
        });
        g.bench_with_input(BenchmarkId::new("tag_hmac_sha256", len), &data, |b, d| {
            b.iter(|| {
                let mut m = hmac.clone();
                m.update(black_box(d));
                black_box(m.finalize().into_bytes())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
