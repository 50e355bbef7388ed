//! Report generation for a 15-object model base (target: under 5 s).
//! The input is the synthetic sample of `aag report --sample 15`: 14
//! objects of 200 sites on the circle plus one spherical array (Q = 14,
//! 1962 sites); SVG and PNG for every figure.

use criterion::{criterion_group, criterion_main, Criterion};

use aag::report::{render, sample, ReportConfig};

fn bench_report(c: &mut Criterion) {
    let mut view = sample::sample_model_base(14, 200, 100, 1);
    view.objects
        .push(sample::sample_sphere_object("sphere", 14, 0.3, 1));
    let mut g = c.benchmark_group("report");
    g.sample_size(10);
    g.bench_function("render_15_objects_svg_png", |b| {
        b.iter(|| render(&view, &ReportConfig::default()).expect("render"))
    });
    g.bench_function("render_15_objects_svg_only", |b| {
        b.iter(|| {
            render(
                &view,
                &ReportConfig {
                    png: false,
                    svg_files: true,
                },
            )
            .expect("render")
        })
    });
    g.finish();
}

criterion_group!(benches, bench_report);
criterion_main!(benches);
