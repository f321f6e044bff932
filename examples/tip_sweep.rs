//! Sweeps starts and goals at distance d ∈ {0} ∪ [1e-16, 1e-6] rad from
//! either tip of several bodies, with several azimuths of approach and spins
//! about the vertical, and reports every request that fails to plan (or, with
//! `--rk4 K`, every K-th plan whose RK4 re-integration misses by > 1e-8).
//!
//! `cargo run --release --example tip_sweep -- [--per-decade N] [--rk4 K] [--tolerance T]`
// Reference values from the platform's own libm (std's f64 methods): a
// second implementation beside the library's pure-Rust one.
#![allow(clippy::disallowed_methods)]
use nalgebra::{UnitQuaternion, Vector2, Vector3};
use plateball::{
    integrate_body_rk4, plan, random_orientation, shared_surface, Configuration, PlanRequest, Shape,
};
use std::f64::consts::{PI, TAU};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Orientation whose contact normal is `d` rad from the `tip` (+1: body +z,
/// −1: body −z), tilted towards body azimuth `az`, spun by `spin` about the
/// world vertical.
fn near_tip(tip: f64, d: f64, az: f64, spin: f64) -> UnitQuaternion<f64> {
    let down = if tip > 0.0 {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI)
    } else {
        UnitQuaternion::identity()
    };
    let axis = nalgebra::Unit::new_normalize(Vector3::new(-az.sin(), az.cos(), 0.0));
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), spin)
        * down
        * UnitQuaternion::from_axis_angle(&axis, d)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .map(|s| s.parse::<f64>().expect("number"))
    };
    let per_decade = arg("--per-decade").unwrap_or(60.0) as usize;
    let rk_every = arg("--rk4").map(|k| k as usize);
    let tolerance = arg("--tolerance");
    let only_shape = arg("--shape").map(|k| k as usize);
    let shapes: Vec<(&str, Shape)> = vec![
        (
            "spheroid 1:2",
            r#"{"kind":"spheroid","equatorial":1,"polar":2}"#.parse::<Shape>().unwrap(),
        ),
        (
            "spheroid 1:0.5",
            r#"{"kind":"spheroid","equatorial":1,"polar":0.5}"#.parse::<Shape>().unwrap(),
        ),
        (
            "egg 1,1.3,0.2",
            r#"{"kind":"egg","equatorial":1,"polar":1.3,"taper":0.2}"#
                .parse::<Shape>()
                .unwrap(),
        ),
        (
            "egg 1,0.5,0.45",
            r#"{"kind":"egg","equatorial":1,"polar":0.5,"taper":0.45}"#
                .parse::<Shape>()
                .unwrap(),
        ),
        (
            "profile",
            r#"{"kind":"profile","radii":[1.0,1.02,1.06,1.1,1.12,1.1,1.06,1.02,1.0]}"#
                .parse::<Shape>()
                .unwrap(),
        ),
    ];
    let mut ds = vec![0.0];
    for i in 0..=(10 * per_decade) {
        ds.push(10f64.powf(-16.0 + i as f64 / per_decade as f64));
    }
    let mut rng = Rng(7);
    let (mut total, mut failed, mut rk_checked, mut rk_failed) = (0usize, 0usize, 0usize, 0usize);
    let mut worst_rk: f64 = 0.0;
    let t0 = std::time::Instant::now();
    for (si, (name, shape)) in shapes.iter().enumerate() {
        if only_shape.is_some_and(|k| k != si) {
            continue;
        }
        let surface = shared_surface(shape).unwrap();
        let size = surface.size;
        let rk_step = match shape {
            Shape::Profile { .. } => 1e-3 / 16.0,
            _ => 1e-3,
        };
        let mut shape_failed = 0;
        for tip in [1.0, -1.0] {
            for (di, &d) in ds.iter().enumerate() {
                // Azimuth/spin: one fixed (the case first reported: approach along body
                // +y, no spin) and one pseudo-random per d.
                for combo in 0..2 {
                    let (az, spin) = if combo == 0 {
                        (PI / 2.0, 0.0)
                    } else {
                        (TAU * rng.next(), TAU * rng.next())
                    };
                    let tip_q = near_tip(tip, d, az, spin);
                    let generic = random_orientation(rng.next(), rng.next(), rng.next());
                    let far = {
                        let (r, a) = (3.0 + 17.0 * rng.next(), TAU * rng.next());
                        Vector2::new(r * a.cos(), r * a.sin()) * size
                    };
                    let near = {
                        let (r, a) = (0.3 + 2.0 * rng.next(), TAU * rng.next());
                        Vector2::new(r * a.cos(), r * a.sin()) * size
                    };
                    let other_tip = near_tip(
                        if rng.next() < 0.5 { 1.0 } else { -1.0 },
                        ds[(di * 7 + 3) % ds.len()],
                        TAU * rng.next(),
                        TAU * rng.next(),
                    );
                    let at = |p: Vector2<f64>, q| Configuration {
                        position: p,
                        orientation: q,
                    };
                    let origin = Vector2::zeros();
                    let cases = [
                        ("start@tip, far goal", at(origin, tip_q), at(far, generic)),
                        (
                            "start@tip, goal identity +3",
                            at(origin, tip_q),
                            at(Vector2::new(3.0 * size, 0.0), UnitQuaternion::identity()),
                        ),
                        (
                            "start@tip, near goal@tip",
                            at(origin, tip_q),
                            at(near, other_tip),
                        ),
                        ("far start, goal@tip", at(far, generic), at(origin, tip_q)),
                        ("near start, goal@tip", at(near, generic), at(origin, tip_q)),
                    ];
                    for (label, start, goal) in cases {
                        total += 1;
                        let mut req = PlanRequest::for_shape(start, goal, shape.clone());
                        if let Some(t) = tolerance {
                            // No finer than `validate` allows (1e-14 per size from the origin).
                            let far = start.position.amax().max(goal.position.amax()) / size;
                            req.options.tolerance = t.max(1e-14 * far * (1.0 + 1e-9));
                        }
                        match plan(&req) {
                            Ok(p) => {
                                if rk_every.is_some_and(|k| total % k == 0) {
                                    rk_checked += 1;
                                    let end = integrate_body_rk4(
                                        &surface,
                                        &start,
                                        &p.maneuver.segments,
                                        rk_step,
                                    );
                                    let e = (end.position_distance(&goal) / size)
                                        .max(end.rotation_distance(&goal));
                                    worst_rk = worst_rk.max(e);
                                    if e > 1e-8 {
                                        rk_failed += 1;
                                        println!("RK4 MISS {name} tip {tip} d {d:e} az {az:.3} spin {spin:.3} {label}: {e:e}");
                                    }
                                }
                            }
                            Err(e) => {
                                failed += 1;
                                shape_failed += 1;
                                if shape_failed <= 100000 {
                                    println!("FAIL {name} tip {tip:+} d {d:e} az {az:.3} spin {spin:.3} {label}: {}",
                                        e.to_string().chars().take(60).collect::<String>());
                                }
                            }
                        }
                    }
                }
            }
        }
        println!(
            "{name}: {shape_failed} failures ({:.0} s so far)",
            t0.elapsed().as_secs_f64()
        );
    }
    println!(
        "total {total}, failed {failed}; rk4 checked {rk_checked}, missed {rk_failed}, worst {worst_rk:e}; {:.0} s",
        t0.elapsed().as_secs_f64()
    );
    if failed + rk_failed > 0 {
        std::process::exit(1);
    }
}
