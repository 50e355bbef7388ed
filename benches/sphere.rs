//! Criterion benchmarks of the 3-DOF case: the AAG builder at Q = 14 (the
//! paper's 1962 sites) and at Q = 316 (998 562 sites, about 10⁶), on the
//! built-in object's features with 10 % noise; the feature computation
//! at Q = 14; and a mesh with a 100 000-vertex face (a cone over a regular
//! 100 000-gon, coordinates written with 6 decimals as OFF): reading it
//! (parse, planarity, triangulation, merging) and its features at Q = 14.

use aag::aag::sphere::{build_sphere_base, sphere_defaults};
use aag::cad::builtin::l_block;
use aag::cad::polyhedron::GENERIC_POSE;
use aag::cad::{
    inject_noise, parse_mesh, sphere_labels, FeatureConfig, MeshFormat, Polyhedron,
    PolyhedronConfig,
};
use aag::labels::ModelBase;
use aag::viewspace::GeodesicSphere;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

fn builder(c: &mut Criterion) {
    let mut g = c.benchmark_group("sphere_builder");
    g.sample_size(10);
    let poly = l_block().rotated(GENERIC_POSE);
    for q in [14usize, 316] {
        let sphere = GeodesicSphere::new(q).expect("valid frequency");
        let clean = sphere_labels("lblock", &poly, &sphere, &FeatureConfig::default());
        let noisy = inject_noise(&clean, 10.0, 1).expect("valid noise");
        g.throughput(Throughput::Elements(sphere.len() as u64));
        let mb = ModelBase::new(vec![noisy.data]).expect("valid data");
        g.bench_with_input(BenchmarkId::from_parameter(q), &mb, |b, mb| {
            b.iter(|| build_sphere_base(mb, &sphere, &sphere_defaults()).expect("builds"))
        });
    }
    g.finish();
}

fn features(c: &mut Criterion) {
    let mut g = c.benchmark_group("sphere_features");
    g.sample_size(10);
    let poly = l_block().rotated(GENERIC_POSE);
    let sphere = GeodesicSphere::new(14).expect("valid frequency");
    g.throughput(Throughput::Elements(sphere.len() as u64));
    g.bench_function("14", |b| {
        b.iter(|| sphere_labels("lblock", &poly, &sphere, &FeatureConfig::default()))
    });
    g.finish();
}

#[path = "../tests/integration/cone.rs"]
mod cone;
use cone::cone_off;

fn big_face(c: &mut Criterion) {
    let mut g = c.benchmark_group("mesh_100k_face");
    g.sample_size(10);
    let text = cone_off(100_000);
    let read = || {
        let mesh = parse_mesh(text.as_bytes(), MeshFormat::Off).expect("parses");
        Polyhedron::from_mesh(&mesh, &PolyhedronConfig::default()).expect("valid")
    };
    g.bench_function("read", |b| b.iter(read));
    let poly = read().rotated(GENERIC_POSE);
    let sphere = GeodesicSphere::new(14).expect("valid frequency");
    g.bench_function("features_14", |b| {
        b.iter(|| sphere_labels("cone", &poly, &sphere, &FeatureConfig::default()))
    });
    g.finish();
}

criterion_group!(benches, builder, features, big_face);
criterion_main!(benches);
