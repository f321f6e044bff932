//! How the seed table is made: continuation over the `(θ, λ)` grid from a
//! multistart on the innermost ring, each cell the shortest solution
//! continued from its solved neighbours. Test code: the table ships in
//! `seed_table.bin`, and `seed_table_is_what_the_builder_makes` rebuilds it
//! (`PLATEBALL_WRITE_SEED_TABLE=1 cargo test --release seed_table`
//! rewrites the file after a deliberate change).

use super::*;
use crate::numeric::{sin_cos, SplitMix64};

/// Iteration cap of the solves that build the table.
const BUILD_ITERATIONS: usize = 80;

/// The canonical goal `(β, ρ)` at `(λ, θ)`.
fn goal_at(lambda: f64, theta: f64) -> (f64, f64) {
    let (s, c) = sin_cos(theta);
    (
        lambda * lambda * c,
        powi(lambda, 3) * powf(s.abs(), 1.5).copysign(s),
    )
}

impl SeedTable {
    fn lambda_at(j: usize) -> f64 {
        LAMBDA_MIN + (LAMBDA_MAX - LAMBDA_MIN) * j as f64 / (LAMBDA_STEPS - 1) as f64
    }

    fn theta_at(i: usize) -> f64 {
        TAU * i as f64 / THETA_STEPS as f64
    }

    /// The cells quantised: each `φ/λ` component in steps of `1/QUANTUM`,
    /// `i16::MIN` in the first component for a missing cell.
    fn quantised(&self) -> Vec<[i16; N]> {
        (0..THETA_STEPS * LAMBDA_STEPS)
            .map(|c| self.get(c / LAMBDA_STEPS, c % LAMBDA_STEPS))
            .map(|cell| match cell {
                Some(c) => c.map(|x| (x * QUANTUM).round().clamp(-32767.0, 32767.0) as i16),
                None => [i16::MIN; N],
            })
            .collect()
    }

    fn build(skew: f64) -> SeedTable {
        let mut cells = vec![None; THETA_STEPS * LAMBDA_STEPS];
        let mut rng = SplitMix64(0x5EED_7AB1E);
        let idx = |i: usize, j: usize| (i % THETA_STEPS) * LAMBDA_STEPS + j;
        // Innermost ring: multistart, continued round the circle, shortest kept.
        let lambda = Self::lambda_at(0);
        let mut previous: Option<[f64; N]> = None;
        for i in 0..THETA_STEPS {
            let (beta, rho) = goal_at(lambda, Self::theta_at(i));
            let p = problem(beta, rho, skew, 1e-13);
            let mut seeds: Vec<[f64; N]> = previous.iter().map(|s| s.map(|x| x * lambda)).collect();
            let restarts = if previous.is_some() { 6 } else { 40 };
            seeds.extend(
                (0..restarts)
                    .map(|_| std::array::from_fn(|_| lambda * 1.6 * (2.0 * rng.next_f64() - 1.0))),
            );
            let best = shortest(&p, &seeds, lambda);
            cells[idx(i, 0)] = best;
            previous = best.or(previous);
        }
        // Then ring by ring outward. Each cell keeps the shortest solution
        // continued from its solved neighbours (the ring inside and the cell
        // before it on its own ring), so a shorter branch found anywhere
        // spreads round the ring.
        for j in 1..LAMBDA_STEPS {
            let lambda = Self::lambda_at(j);
            for i in 0..THETA_STEPS {
                let (beta, rho) = goal_at(lambda, Self::theta_at(i));
                let p = problem(beta, rho, skew, 1e-13);
                let around = [
                    cells[idx(i, j - 1)],
                    cells[idx(i + 1, j - 1)],
                    cells[idx(i + THETA_STEPS - 1, j - 1)],
                    cells[idx(i + THETA_STEPS - 1, j)],
                ];
                let mut seeds: Vec<[f64; N]> = around
                    .iter()
                    .flatten()
                    .map(|s| s.map(|x| x * lambda))
                    .collect();
                if cells[idx(i, j - 1)].is_none() {
                    let scale = lambda.min(1.5) * 1.6;
                    seeds
                        .extend((0..12).map(|_| {
                            std::array::from_fn(|_| scale * (2.0 * rng.next_f64() - 1.0))
                        }));
                }
                cells[idx(i, j)] = shortest(&p, &seeds, lambda);
            }
        }
        SeedTable {
            skew,
            cells: Cells::Built(cells),
        }
    }
}

/// The stored form of tables: per table, per θ column and component, the
/// quantised values along λ as differences from the previous ring (the
/// seeds vary smoothly with λ), every value's low bytes and then its high
/// bytes. Only what the download weighs differs from plain `i16`s:
/// 57 KB either way, 36 KB instead of 51 KB gzipped.
fn encode(tables: &[SeedTable]) -> Vec<u8> {
    let mut values: Vec<i16> = Vec::with_capacity(tables.len() * TABLE_BYTES / 2);
    for table in tables {
        let q = table.quantised();
        for i in 0..THETA_STEPS {
            for k in 0..N {
                let mut previous = 0i16;
                for j in 0..LAMBDA_STEPS {
                    let cell = q[i * LAMBDA_STEPS + j];
                    if cell[0] == i16::MIN {
                        values.push(i16::MIN);
                        continue;
                    }
                    values.push(cell[k].wrapping_sub(previous));
                    previous = cell[k];
                }
            }
        }
    }
    let low = values.iter().map(|v| v.to_le_bytes()[0]);
    let high = values.iter().map(|v| v.to_le_bytes()[1]);
    low.chain(high).collect()
}

/// The stored form of freshly built tables.
fn built_bytes() -> Vec<u8> {
    let tables: Vec<SeedTable> = SKEWS.iter().map(|&s| SeedTable::build(s)).collect();
    encode(&tables)
}

/// Scaled solution `φ/λ` of the shortest converged seed.
fn shortest(p: &Problem, seeds: &[[f64; N]], lambda: f64) -> Option<[f64; N]> {
    seeds
        .iter()
        .filter_map(|s| p.solve(s, BUILD_ITERATIONS).ok())
        .map(|sol| (p.path_length(&sol.phi), sol.phi))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, phi)| std::array::from_fn(|k| phi[k] / lambda))
}

#[test]
fn homogeneous_coordinates_invert() {
    for (beta, rho) in [
        (0.3, -1.2),
        (-2.0, 0.0),
        (0.0, 4.0),
        (1e-6, 1e-9),
        (PI, -TAU),
    ] {
        let (l, t) = homogeneous(beta, rho);
        let (b, r) = goal_at(l, t);
        assert!(
            (b - beta).abs() < 1e-12 && (r - rho).abs() < 1e-12,
            "{beta} {rho}: {b} {r}"
        );
    }
}

/// The stored tables are what `build` makes today: a change to the
/// solver, the flows or the numerics that changes the table fails here.
/// `PLATEBALL_WRITE_SEED_TABLE=1 cargo test --release seed_table` rewrites
/// the file.
#[test]
fn seed_table_is_what_the_builder_makes() {
    let fresh = built_bytes();
    if std::env::var_os("PLATEBALL_WRITE_SEED_TABLE").is_some() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/src/planner/canonical/seed_table.bin"
        );
        std::fs::write(path, &fresh).unwrap();
    }
    assert_eq!(fresh.len(), SEED_TABLE.len());
    assert!(
        fresh == SEED_TABLE,
        "src/planner/canonical/seed_table.bin is stale: rebuild it with \
         PLATEBALL_WRITE_SEED_TABLE=1 cargo test --release seed_table"
    );
    // Reading is exact: re-encoding the stored tables gives the same bytes.
    assert_eq!(encode(SeedTable::shared()), SEED_TABLE);
}
