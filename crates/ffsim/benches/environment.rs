//! Cost of one evaluation of each environment model (issue #12): EGM96
//! 20×20 gravity (the non-central sum), the Earth's orientation over a run
//! (interpolated series, exact rotation angle), NRLMSISE-00 total density,
//! IGRF-14 at degree 13. Inputs vary from call to call.
//!
//! `cargo bench -p ffsim --bench environment`; results in docs/benchmarks.md.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ffsim::astro::earth_orientation::{EarthOrientation, EopSource};
use ffsim::env::atmosphere::nrlmsise::density_at;
use ffsim::env::atmosphere::space_weather::SpaceWeather;
use ffsim::env::gravity::gfc::ShippedField;
use ffsim::env::gravity::harmonics::HarmonicField;
use ffsim::env::magnetic::MagneticModel;
use nalgebra::Vector3;

fn models(c: &mut Criterion) {
    let mut group = c.benchmark_group("environment");
    let field = HarmonicField::new(ShippedField::Egm96.coefficients(), 20, 20).unwrap();
    let mut k = 0u32;
    let mut position = move || {
        k = k.wrapping_add(1);
        let a = f64::from(k % 977) * 0.0123;
        Vector3::new(6.9e6 * a.cos(), 6.9e6 * a.sin() * 0.6, 6.9e6 * a.sin() * 0.8)
    };
    group.bench_function("gravity EGM96 20x20", |b| b.iter(|| black_box(field.acceleration(&position()))));
    let start = 8.3e8;
    let earth = EarthOrientation::for_run(start, 86_400.0, EopSource::ZERO).unwrap();
    let mut t = start;
    group.bench_function("earth orientation (interpolated)", |b| {
        b.iter(|| {
            t = if t > start + 86_000.0 { start } else { t + 0.7 };
            black_box(earth.gcrf_to_itrf(t))
        })
    });
    let weather = SpaceWeather { f107: 150.0, f107a: 140.0, ap: 12.0 };
    let mut s = 0.0;
    group.bench_function("NRLMSISE-00 density", |b| {
        b.iter(|| {
            s = (s + 37.0) % 86_400.0;
            black_box(density_at(80, s, 0.7 * (s / 86_400.0 - 0.5), s / 86_400.0 * 6.2, 300e3 + s, &weather))
        })
    });
    let tt = 8.3e8;
    group.bench_function("IGRF-14 degree 13", |b| {
        b.iter(|| black_box(MagneticModel::Igrf14.field_ecef(&position(), tt).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, models);
criterion_main!(benches);
