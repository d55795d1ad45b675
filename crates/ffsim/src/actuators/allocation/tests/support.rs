//! Shared helpers of the allocation tests: a seeded generator, the test
//! layouts, and the independent brute-force vertex enumeration the
//! allocator is checked against.

use nalgebra::{DMatrix, DVector, Matrix6xX, Vector3, Vector6};

pub(super) const G0: f64 = 9.80665;

/// xorshift64* — a tiny seeded generator for reproducible cases.
pub(super) struct Rng(u64);

impl Rng {
    pub(super) fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub(super) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    pub(super) fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// Wrench matrix from positions (m, from the centre of mass) and unit
/// directions, body axes.
pub(super) fn wrench_matrix(layout: &[(Vector3<f64>, Vector3<f64>)]) -> Matrix6xX<f64> {
    let mut w = Matrix6xX::zeros(layout.len());
    for (j, (r, d)) in layout.iter().enumerate() {
        let d = d.normalize();
        let t = r.cross(&d);
        w.set_column(j, &Vector6::new(d.x, d.y, d.z, t.x, t.y, t.z));
    }
    w
}

/// Twelve thrusters in six collocated opposed pairs, arm L = 0.5 m:
/// thrusters 2k, 2k+1 form pair k; pairs 0, 1 at (0, ±L, 0) push ±x,
/// pairs 2, 3 at (0, 0, ±L) push ±y, pairs 4, 5 at (±L, 0, 0) push ±z.
pub(super) fn twelve_pairs() -> Vec<(Vector3<f64>, Vector3<f64>)> {
    twelve_pairs_with_arm(0.5)
}

/// [`twelve_pairs`] with arm `l`, m.
pub(super) fn twelve_pairs_with_arm(l: f64) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let sites = [
        (Vector3::new(0.0, l, 0.0), Vector3::x()),
        (Vector3::new(0.0, -l, 0.0), Vector3::x()),
        (Vector3::new(0.0, 0.0, l), Vector3::y()),
        (Vector3::new(0.0, 0.0, -l), Vector3::y()),
        (Vector3::new(l, 0.0, 0.0), Vector3::z()),
        (Vector3::new(-l, 0.0, 0.0), Vector3::z()),
    ];
    sites.iter().flat_map(|&(r, d)| [(r, d), (r, -d)]).collect()
}

/// Eight canted thrusters at the corners r = (sx, sy, sz)/2 of a 1 m
/// cube centred on the centre of mass, pushing along the unit vectors
/// d = (sx, −2 sy, −2)/3 on the top face (sz = +1) and
/// d = (−2 sx, sy, 2)/3 on the bottom one: all towards the middle plane
/// z = 0, the top ones mainly along ∓y, the bottom ones along ∓x, so that
/// no two are opposed (the smallest dᵢ·dⱼ is −8/9). Every exhaust −d
/// leaves the cube (d·r = −1/2 < 0). Per newton the top thrusters turn
/// ±0.5 N·m about y and z, the bottom ones about x and z.
pub(super) fn corners8() -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let mut layout = Vec::new();
    for sz in [1.0, -1.0] {
        for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
            let r = Vector3::new(sx, sy, sz) * 0.5;
            let d = if sz > 0.0 { Vector3::new(sx, -2.0 * sy, -2.0) } else { Vector3::new(-2.0 * sx, sy, 2.0) } / 3.0;
            layout.push((r, d));
        }
    }
    layout
}

pub(super) fn to_dmatrix(w: &Matrix6xX<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(6, w.ncols(), |i, j| w[(i, j)])
}

/// Independent check: the minimum of cᵀf over W f = target, 0 ≤ f ≤ u by
/// enumerating every basic solution (m columns basic, the rest at a
/// bound) of a full-row-rank m × n W; `None` if none is feasible (to
/// `tol` × u).
pub(super) fn brute_force(
    w: &DMatrix<f64>,
    upper: &[f64],
    cost: &[f64],
    target: &DVector<f64>,
    tol: f64,
) -> Option<f64> {
    let (m, n) = w.shape();
    let mut best: Option<f64> = None;
    for mask in 0u32..(1 << n) {
        if mask.count_ones() as usize != m {
            continue;
        }
        let basic: Vec<usize> = (0..n).filter(|j| mask & (1 << j) != 0).collect();
        let nonbasic: Vec<usize> = (0..n).filter(|j| mask & (1 << j) == 0).collect();
        let b = DMatrix::from_fn(m, m, |i, k| w[(i, basic[k])]);
        let col_norms: f64 = basic.iter().map(|&j| w.column(j).norm()).product();
        if b.determinant().abs() <= 1e-10 * col_norms {
            continue;
        }
        let lu = b.lu();
        for pattern in 0u32..(1 << nonbasic.len()) {
            let mut f = vec![0.0; n];
            for (k, &j) in nonbasic.iter().enumerate() {
                if pattern & (1 << k) != 0 {
                    f[j] = upper[j];
                }
            }
            let mut rhs = target.clone();
            for &j in &nonbasic {
                rhs -= w.column(j) * f[j];
            }
            let Some(xb) = lu.solve(&rhs) else { continue };
            let ok = basic.iter().zip(xb.iter()).all(|(&j, &v)| v >= -tol * upper[j] && v <= upper[j] * (1.0 + tol));
            if ok {
                for (&j, &v) in basic.iter().zip(xb.iter()) {
                    f[j] = v.clamp(0.0, upper[j]);
                }
                let c: f64 = f.iter().zip(cost).map(|(f, c)| f * c).sum();
                best = Some(best.map_or(c, |b: f64| b.min(c)));
            }
        }
    }
    best
}

/// The twelve-pair layout decouples into three planes (force x, torque
/// z), (force y, torque x), (force z, torque y) of four thrusters each:
/// brute force each plane and add.
pub(super) fn twelve_brute_force(
    w: &Matrix6xX<f64>,
    upper: &[f64],
    cost: &[f64],
    target: &Vector6<f64>,
    tol: f64,
) -> Option<f64> {
    let planes = [([0, 5], 0..4), ([1, 3], 4..8), ([2, 4], 8..12)];
    let mut total = 0.0;
    for (rows, cols) in planes {
        for j in cols.clone() {
            for i in 0..6 {
                if !rows.contains(&i) {
                    assert_eq!(w[(i, j)], 0.0, "the layout does not decouple");
                }
            }
        }
        let wp = DMatrix::from_fn(2, 4, |i, k| w[(rows[i], cols.start + k)]);
        let tp = DVector::from_fn(2, |i, _| target[rows[i]]);
        total += brute_force(&wp, &upper[cols.clone()], &cost[cols.clone()], &tp, tol)?;
    }
    Some(total)
}

pub(super) fn total_cost(f: &[f64], cost: &[f64]) -> f64 {
    f.iter().zip(cost).map(|(f, c)| f * c).sum()
}

/// ‖W f − s w‖∞ / ‖w‖∞.
pub(super) fn relative_residual(w: &Matrix6xX<f64>, f: &[f64], scale: f64, wrench: &Vector6<f64>) -> f64 {
    let produced = w * DVector::from_column_slice(f);
    let miss = Vector6::from_fn(|i, _| produced[i] - scale * wrench[i]);
    miss.amax() / wrench.amax()
}

pub(super) fn assert_within_bounds(f: &[f64], upper: &[f64]) {
    for (j, (&f, &u)) in f.iter().zip(upper).enumerate() {
        assert!((0.0..=u).contains(&f), "thruster {j}: {f} outside [0, {u}]");
    }
}

pub(super) fn random_isp_costs(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| 1.0 / (rng.range(60.0, 230.0) * G0)).collect()
}

/// Largest t in [0, 1] at which `feasible(t w)`, by bisection.
pub(super) fn bisect(mut feasible: impl FnMut(f64) -> bool) -> f64 {
    if feasible(1.0) {
        return 1.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if feasible(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// A random f in the box with some thrusts at a bound, and W f.
pub(super) fn reachable_wrench(rng: &mut Rng, w: &Matrix6xX<f64>, upper: &[f64]) -> Vector6<f64> {
    let f: Vec<f64> = upper
        .iter()
        .map(|&u| match rng.below(5) {
            0 => 0.0,
            1 => u,
            _ => rng.range(0.0, u),
        })
        .collect();
    let produced = w * DVector::from_column_slice(&f);
    Vector6::from_fn(|i, _| produced[i])
}

/// A random direction of magnitude `size` N (force) and `size` × 0.5 N·m (torque).
pub(super) fn random_wrench(rng: &mut Rng, size: f64) -> Vector6<f64> {
    Vector6::from_fn(|i, _| rng.range(-1.0, 1.0) * size * if i < 3 { 1.0 } else { 0.5 })
}
