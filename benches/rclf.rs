//! `cargo bench --bench rclf`: one evaluation of the kinematic RCLF law (target under 1 us).

use criterion::{criterion_group, criterion_main, Criterion};
use missionc::control::rclf::{
    kinematic_schedule, Envelope, ErrorFrame, KinematicRclf, MinNormStep, Reference, ScheduleMetric,
};
use missionc::model::kinematic::RateLimits;
use nalgebra::{SVector, Vector3};
use std::hint::black_box;

fn bench_law(c: &mut Criterion) {
    let deg = |d: f64| d.to_radians();
    // Thesis Table 4.1 limits, the four operating points of Table 4.3.
    let limits = RateLimits {
        climb_rate_radps: (deg(-10.0), deg(10.0)),
        turn_rate_radps: (deg(-20.0), deg(20.0)),
        accel_mps2: (-1.25, 1.25),
    };
    let metric = ScheduleMetric {
        path_angle_span_rad: deg(90.0),
        speed_span_mps: 19.9,
    };
    let points = [
        (deg(10.0), deg(90.0), 13.0),
        (deg(10.0), deg(180.0), 13.0),
        (deg(10.0), deg(270.0), 13.0),
        (deg(10.0), deg(0.0), 13.0),
    ];
    let schedule = kinematic_schedule(
        &points,
        &[100.0, 100.0, 1e4, 10.0, 10.0, 10.0],
        1e4,
        &limits,
        metric,
    )
    .expect("thesis points are stabilisable");
    let law = KinematicRclf {
        schedule,
        m_diag: SVector::<f64, 6>::new(0.1, 0.1, 0.1, 0.001, 1e5, 1e6),
        wind_bound_mps: 1.5,
        limits,
        envelope: Envelope {
            path_angle_rad: (-45f64.to_radians(), 45f64.to_radians()),
            speed_mps: (0.1, 20.0),
        },
        frame: ErrorFrame::default(),
        step: MinNormStep::default(),
    };
    let reference = Reference {
        state: SVector::<f64, 6>::new(100.0, 200.0, 30.0, deg(10.0), deg(100.0), 13.0),
        rates: SVector::<f64, 3>::new(0.0, deg(0.6), 0.0),
        ground_velocity_mps: Vector3::new(-2.2, 12.6, 2.3),
    };
    let x = SVector::<f64, 6>::new(101.0, 198.5, 30.4, deg(9.0), deg(103.0), 12.5);
    c.bench_function("kinematic RCLF law, 4-point schedule", |b| {
        b.iter(|| {
            law.control(
                black_box(&x),
                black_box(&reference),
                black_box(&Vector3::new(1.0, 1.0, 0.5)),
            )
        })
    });
}

criterion_group!(benches, bench_law);
criterion_main!(benches);
