//! Tests of the allocator, the internal simplex and the span check, against
//! brute-force vertex enumeration and bisection (helpers in `support`).

mod support;

use super::simplex::{BoundedSimplex, Status, BLAND_AFTER};
use super::*;
use nalgebra::{DVector, Vector3};
use support::*;

#[test]
fn twelve_pairs_reproduce_feasible_wrenches_at_minimum_cost() {
    let w = wrench_matrix(&twelve_pairs());
    let mut rng = Rng::new(1);
    let upper = vec![1e-3; 12];
    let mut worst_iterations = 0;
    for costs_equal in [true, false] {
        let cost = if costs_equal { vec![1.0 / (220.0 * G0); 12] } else { random_isp_costs(&mut rng, 12) };
        let mut allocator = Allocator::new(w.clone(), upper.clone(), cost.clone()).unwrap();
        let mut f = vec![0.0; 12];
        for case in 0..200 {
            let wrench = reachable_wrench(&mut rng, &w, &upper);
            if wrench.amax() == 0.0 {
                continue;
            }
            let a = allocator.allocate(&wrench, &mut f).unwrap();
            worst_iterations = worst_iterations.max(allocator.last_iterations());
            assert_eq!(a.scale, 1.0, "case {case}");
            assert_within_bounds(&f, &upper);
            let residual = relative_residual(&w, &f, 1.0, &wrench);
            assert!(residual < 1e-12, "case {case}: residual {residual:e}");
            let best = twelve_brute_force(&w, &upper, &cost, &wrench, 1e-12).unwrap();
            let got = total_cost(&f, &cost);
            assert!((got - best).abs() <= 1e-9 * best, "case {case}: cost {got:e}, brute force {best:e}");
            if case < 10 {
                let full =
                    brute_force(&to_dmatrix(&w), &upper, &cost, &DVector::from_column_slice(wrench.as_slice()), 1e-12);
                let full = full.unwrap();
                assert!((got - full).abs() <= 1e-9 * full, "case {case}: cost {got:e}, full brute force {full:e}");
            }
        }
    }
    assert!(worst_iterations <= 40, "worst iteration count {worst_iterations}");
    eprintln!("twelve pairs, feasible: worst iterations {worst_iterations}");
}

#[test]
fn twelve_pairs_scale_infeasible_wrenches_along_their_direction() {
    let w = wrench_matrix(&twelve_pairs());
    let mut rng = Rng::new(2);
    let upper = vec![1e-3; 12];
    let cost = random_isp_costs(&mut rng, 12);
    let mut allocator = Allocator::new(w.clone(), upper.clone(), cost.clone()).unwrap();
    let mut f = vec![0.0; 12];
    let mut worst_iterations = 0;
    let mut scaled = 0;
    for case in 0..200 {
        let size = rng.range(1e-3, 2e-2);
        let wrench = random_wrench(&mut rng, size);
        let a = allocator.allocate(&wrench, &mut f).unwrap();
        worst_iterations = worst_iterations.max(allocator.last_iterations());
        assert_within_bounds(&f, &upper);
        let expected = bisect(|t| twelve_brute_force(&w, &upper, &cost, &(wrench * t), 1e-13).is_some());
        assert!((a.scale - expected).abs() < 1e-9, "case {case}: scale {} vs bisection {expected}", a.scale);
        let residual = relative_residual(&w, &f, a.scale, &wrench);
        assert!(residual < 1e-12, "case {case}: residual {residual:e}");
        if a.scale < 1.0 {
            scaled += 1;
            let best = twelve_brute_force(&w, &upper, &cost, &(wrench * a.scale), 1e-9).unwrap();
            let got = total_cost(&f, &cost);
            assert!((got - best).abs() <= 1e-6 * best, "case {case}: cost {got:e}, brute force {best:e}");
        }
    }
    assert!(scaled > 150, "only {scaled} cases beyond authority");
    assert!(worst_iterations <= 40, "worst iteration count {worst_iterations}");
    eprintln!("twelve pairs, scaled: worst iterations {worst_iterations}");
}

#[test]
fn arms_and_thrust_sizes_of_any_scale_stay_exact() {
    let mut rng = Rng::new(10);
    for l in [1e-3, 0.5, 20.0] {
        for fmax in [1e-6, 1e-3, 10.0] {
            let w = wrench_matrix(&twelve_pairs_with_arm(l));
            let upper = vec![fmax; 12];
            let cost = random_isp_costs(&mut rng, 12);
            let mut allocator = Allocator::new(w.clone(), upper.clone(), cost.clone()).unwrap();
            let mut f = vec![0.0; 12];
            for case in 0..20 {
                let wrench = if case % 2 == 0 {
                    reachable_wrench(&mut rng, &w, &upper)
                } else {
                    Vector6::from_fn(|i, _| rng.range(-3.0, 3.0) * fmax * if i < 3 { 1.0 } else { l })
                };
                let a = allocator.allocate(&wrench, &mut f).unwrap();
                assert_within_bounds(&f, &upper);
                let residual = relative_residual(&w, &f, a.scale, &wrench) / a.scale;
                assert!(residual < 1e-12, "l {l} fmax {fmax} case {case}: residual {residual:e}");
                let expected = bisect(|t| twelve_brute_force(&w, &upper, &cost, &(wrench * t), 1e-13).is_some());
                assert!((a.scale - expected).abs() < 1e-9, "l {l} fmax {fmax} case {case}");
                let tol = if a.scale < 1.0 { 1e-9 } else { 1e-12 };
                let best = twelve_brute_force(&w, &upper, &cost, &(wrench * a.scale), tol).unwrap();
                let got = total_cost(&f, &cost);
                let allowed = if a.scale < 1.0 { 1e-6 } else { 1e-9 };
                assert!((got - best).abs() <= allowed * best, "l {l} fmax {fmax} case {case}: {got:e} vs {best:e}");
            }
        }
    }
}

#[test]
fn corners8_layout_spans_and_allocates_like_brute_force() {
    let layout = corners8();
    for (i, (r, d)) in layout.iter().enumerate() {
        assert!((d.norm() - 1.0).abs() < 1e-15 && r.dot(d) < 0.0, "exhaust into the cube");
        for (_, e) in &layout[i + 1..] {
            assert!(d.dot(e) > -0.9, "opposed thrusters");
        }
    }
    let w = wrench_matrix(&layout);
    assert_eq!(missing_direction(&w), None);
    // Every thruster of this layout is needed (seven one-sided thrusters
    // can span R⁶ in general, but not seven of these).
    for k in 0..8 {
        let mut fewer = layout.clone();
        fewer.remove(k);
        let missing = missing_direction(&wrench_matrix(&fewer));
        let expected = if k == 4 || k == 7 { "-force x" } else { "+force x" };
        assert_eq!(missing.map(|d| d.to_string()).as_deref(), Some(expected), "without thruster {k}");
    }
    let mut unit = Allocator::new(w.clone(), vec![1.0; 8], vec![1.0; 8]).unwrap();
    let mut g = vec![0.0; 8];
    let authority: Vec<f64> = (0..12)
        .map(|k| {
            let mut e = Vector6::zeros();
            e[k / 2] = if k % 2 == 0 { 100.0 } else { -100.0 };
            100.0 * unit.allocate(&e, &mut g).unwrap().scale
        })
        .collect();
    // Per newton of maximum thrust: force x, y 4/3 and z 8/3 (the four
    // bottom thrusters at full thrust give +z alone); torque x, y 1 and z 2.
    let expected = [4.0 / 3.0, 4.0 / 3.0, 8.0 / 3.0, 1.0, 1.0, 2.0];
    for (k, a) in authority.iter().enumerate() {
        assert!((a - expected[k / 2]).abs() < 1e-12, "axis {k}: {a}");
    }
    let wd = to_dmatrix(&w);
    let mut rng = Rng::new(3);
    let upper = vec![1e-3; 8];
    let cost = random_isp_costs(&mut rng, 8);
    let mut allocator = Allocator::new(w.clone(), upper.clone(), cost.clone()).unwrap();
    let mut f = vec![0.0; 8];
    let (mut feasible, mut scaled, mut worst_iterations) = (0, 0, 0);
    for case in 0..200 {
        let wrench = if case % 2 == 0 { reachable_wrench(&mut rng, &w, &upper) } else { random_wrench(&mut rng, 3e-3) };
        let a = allocator.allocate(&wrench, &mut f).unwrap();
        worst_iterations = worst_iterations.max(allocator.last_iterations());
        assert_within_bounds(&f, &upper);
        let target = |t: f64| DVector::from_fn(6, |i, _| wrench[i] * t);
        let expected = bisect(|t| brute_force(&wd, &upper, &cost, &target(t), 1e-13).is_some());
        assert!((a.scale - expected).abs() < 1e-9, "case {case}: scale {} vs bisection {expected}", a.scale);
        assert!(a.scale > 0.0, "case {case}: a spanning layout reaches every direction");
        let residual = relative_residual(&w, &f, a.scale, &wrench);
        assert!(residual < 1e-12, "case {case}: residual {residual:e}");
        let tol = if a.scale < 1.0 { 1e-9 } else { 1e-12 };
        let best = brute_force(&wd, &upper, &cost, &target(a.scale), tol).unwrap();
        let got = total_cost(&f, &cost);
        let allowed = if a.scale < 1.0 { 1e-6 } else { 1e-9 };
        assert!((got - best).abs() <= allowed * best, "case {case}: cost {got:e}, brute force {best:e}");
        if a.scale == 1.0 {
            feasible += 1;
        } else {
            scaled += 1;
        }
    }
    assert!(feasible >= 100 && scaled >= 50, "{feasible} feasible, {scaled} scaled");
    assert!(worst_iterations <= 40, "worst iteration count {worst_iterations}");
    eprintln!("corners8: worst iterations {worst_iterations}");
}

#[test]
fn random_layouts_match_vertex_enumeration() {
    let mut rng = Rng::new(4);
    let mut worst_iterations = 0;
    for layout in 0..30 {
        let n = 7 + rng.below(4);
        let w = Matrix6xX::from_fn(n, |i, _| rng.range(-1.0, 1.0) * if i < 3 { 1.0 } else { 0.7 });
        let upper: Vec<f64> = (0..n).map(|_| rng.range(0.2e-3, 2e-3)).collect();
        let cost = random_isp_costs(&mut rng, n);
        let mut allocator = Allocator::new(w.clone(), upper.clone(), cost.clone()).unwrap();
        let mut f = vec![0.0; n];
        // Brute-force max s over the vertices of W f − s w = 0, 0 ≤ f ≤ u, 0 ≤ s ≤ 1.
        let mut extended_upper = upper.clone();
        extended_upper.push(1.0);
        for case in 0..6 {
            let wrench =
                if case % 2 == 0 { reachable_wrench(&mut rng, &w, &upper) } else { random_wrench(&mut rng, 2e-3) };
            let a = allocator.allocate(&wrench, &mut f).unwrap();
            worst_iterations = worst_iterations.max(allocator.last_iterations());
            assert_within_bounds(&f, &upper);
            let mut extended = to_dmatrix(&w).insert_column(n, 0.0);
            for i in 0..6 {
                extended[(i, n)] = -wrench[i];
            }
            let mut minus_s = vec![0.0; n];
            minus_s.push(-1.0);
            let zero = DVector::zeros(6);
            let s_best = -brute_force(&extended, &extended_upper, &minus_s, &zero, 1e-12).unwrap();
            assert!((a.scale - s_best).abs() < 1e-9, "layout {layout} case {case}: {} vs {s_best}", a.scale);
            let residual = relative_residual(&w, &f, a.scale, &wrench);
            assert!(residual < 1e-12, "layout {layout} case {case}: residual {residual:e}");
            if a.scale == 1.0 {
                let target = DVector::from_column_slice(wrench.as_slice());
                let best = brute_force(&to_dmatrix(&w), &upper, &cost, &target, 1e-12).unwrap();
                let got = total_cost(&f, &cost);
                assert!((got - best).abs() <= 1e-9 * best, "layout {layout} case {case}: {got:e} vs {best:e}");
            }
        }
    }
    eprintln!("random layouts: worst iterations {worst_iterations}");
}

#[test]
fn span_check_accepts_twelve_pairs_and_names_what_a_removed_thruster_leaves_out() {
    let layout = twelve_pairs();
    assert_eq!(missing_direction(&wrench_matrix(&layout)), None);
    // Thruster 0 (pair 0, +x at (0, L, 0)) gives +force x with -torque z:
    // the rest of its plane can no longer push +x without turning.
    let mut without = layout.clone();
    without.remove(0);
    let missing = missing_direction(&wrench_matrix(&without)).unwrap();
    assert_eq!(missing, SignedAxis { axis: WrenchAxis::ForceX, positive: true });
    assert_eq!(missing.to_string(), "+force x");
    // Thruster 9 (pair 4, -z at (L, 0, 0)): -force z with +torque y.
    let mut without = layout.clone();
    without.remove(9);
    let missing = missing_direction(&wrench_matrix(&without)).unwrap();
    assert_eq!(missing.to_string(), "-force z");
    // Thruster 3 (pair 1, -x at (0, -L, 0)): -force x with -torque z;
    // the other -x thruster turns +z and nothing else turns -z.
    let mut without = layout;
    without.remove(3);
    let missing = missing_direction(&wrench_matrix(&without)).unwrap();
    assert_eq!(missing.to_string(), "-force x");
}

#[test]
fn span_check_rejects_zero_torques() {
    let origin = Vector3::zeros();
    let layout: Vec<_> =
        [Vector3::x(), Vector3::y(), Vector3::z()].iter().flat_map(|&d| [(origin, d), (origin, -d)]).collect();
    let missing = missing_direction(&wrench_matrix(&layout)).unwrap();
    assert_eq!(missing.to_string(), "+torque x");
    // And the allocator produces no torque at all: s = 0, f = 0.
    let w = wrench_matrix(&layout);
    let mut allocator = Allocator::new(w.clone(), vec![1.0; 6], vec![1.0; 6]).unwrap();
    let mut f = vec![1.0; 6];
    let a = allocator.allocate(&Vector6::new(0.1, 0.0, 0.0, 0.0, 0.0, 0.2), &mut f).unwrap();
    assert_eq!(a.scale, 0.0);
    assert!(f.iter().all(|&f| f == 0.0));
}

#[test]
fn round_off_in_the_layout_is_not_authority() {
    // Eight thrusters in the xy-plane (force x, y and torque z only), with
    // same-signed round-off (as from cos 90°) in the out-of-plane rows.
    let l = 0.5;
    let mut layout = Vec::new();
    for (r, d) in [(Vector3::new(0.0, l, 0.0), Vector3::x()), (Vector3::new(l, 0.0, 0.0), Vector3::y())] {
        for (r, d) in [(r, d), (-r, d)] {
            layout.extend([(r, d), (r, -d)]);
        }
    }
    let mut w = wrench_matrix(&layout);
    for j in 0..8 {
        for i in [2, 3, 4] {
            assert_eq!(w[(i, j)], 0.0);
            w[(i, j)] = 6e-17 * (1.0 + j as f64 / 10.0);
        }
    }
    assert_eq!(missing_direction(&w).map(|d| d.to_string()).as_deref(), Some("+force z"));
    let upper = vec![1e-3; 8];
    let mut allocator = Allocator::new(w.clone(), upper.clone(), vec![1.0; 8]).unwrap();
    let mut f = vec![0.0; 8];
    let mut rng = Rng::new(9);
    for case in 0..50 {
        let wrench =
            Vector6::new(rng.range(-1e-3, 1e-3), rng.range(-1e-3, 1e-3), 0.0, 0.0, 0.0, rng.range(-2e-4, 2e-4));
        let a = allocator.allocate(&wrench, &mut f).unwrap();
        assert_eq!(a.scale, 1.0, "case {case}");
        assert!(relative_residual(&w, &f, 1.0, &wrench) < 1e-12, "case {case}");
    }
}

#[test]
fn signed_axes_display_as_names() {
    let names: Vec<String> = WrenchAxis::ALL
        .iter()
        .flat_map(|&axis| [true, false].map(|positive| SignedAxis { axis, positive }.to_string()))
        .collect();
    assert_eq!(
        names,
        [
            "+force x",
            "-force x",
            "+force y",
            "-force y",
            "+force z",
            "-force z",
            "+torque x",
            "-torque x",
            "+torque y",
            "-torque y",
            "+torque z",
            "-torque z"
        ]
    );
    let e = SignedAxis { axis: WrenchAxis::TorqueY, positive: false }.unit();
    assert_eq!(e, Vector6::new(0.0, 0.0, 0.0, 0.0, -1.0, 0.0));
}

#[test]
fn the_cheaper_of_two_equivalent_thrusters_is_used() {
    let mut layout = twelve_pairs();
    layout.push(layout[0]);
    let w = wrench_matrix(&layout);
    let upper = vec![1e-3; 13];
    let allocator = |cheap: usize| {
        let mut cost = vec![1.0 / (200.0 * G0); 13];
        cost[cheap] = 1.0 / (300.0 * G0);
        Allocator::new(w.clone(), upper.clone(), cost).unwrap()
    };
    // Half of one thruster's push: the cheaper copy does it all.
    let wrench = w.column(0) * 0.5e-3;
    let mut f = vec![0.0; 13];
    for (cheap, dear) in [(12, 0), (0, 12)] {
        let a = allocator(cheap).allocate(&wrench, &mut f).unwrap();
        assert_eq!(a.scale, 1.0);
        assert!((f[cheap] - 0.5e-3).abs() < 1e-15, "{f:?}");
        assert_eq!(f[dear], 0.0, "{f:?}");
    }
    // One and a half: the cheaper at its maximum, the dearer the rest.
    let wrench = w.column(0) * 1.5e-3;
    let a = allocator(12).allocate(&wrench, &mut f).unwrap();
    assert_eq!(a.scale, 1.0);
    assert!((f[12] - 1e-3).abs() < 1e-15 && (f[0] - 0.5e-3).abs() < 1e-15, "{f:?}");
    assert!(f[1..12].iter().all(|&f| f.abs() < 1e-15), "{f:?}");
}

#[test]
fn degenerate_layouts_terminate_with_exact_answers() {
    let base = wrench_matrix(&twelve_pairs());
    let upper = vec![1e-3; 12];
    let cost = vec![1.0; 12];
    let mut reference = Allocator::new(base.clone(), upper.clone(), cost.clone()).unwrap();
    // Every column five times, zero columns interleaved.
    let mut columns = Vec::new();
    for j in 0..12 {
        for _ in 0..5 {
            columns.push(base.column(j).into_owned());
        }
        if j % 3 == 0 {
            columns.push(Vector6::zeros());
        }
    }
    let n = columns.len();
    assert!(n <= 64);
    let w = Matrix6xX::from_columns(&columns);
    let up = vec![0.2e-3; n];
    let mut allocator = Allocator::new(w.clone(), up.clone(), vec![1.0; n]).unwrap();
    let mut free = Allocator::new(w.clone(), up.clone(), vec![0.0; n]).unwrap();
    let mut rng = Rng::new(5);
    let (mut f, mut g) = (vec![0.0; n], vec![0.0; 12]);
    let mut worst_iterations = 0;
    for case in 0..100 {
        let wrench = match case % 4 {
            0 => reachable_wrench(&mut rng, &base, &upper),
            // A vertex: whole thrusters on.
            1 => (0..12).filter(|_| rng.below(2) == 0).map(|j| base.column(j) * 1e-3).sum(),
            2 => base.column(rng.below(12)) * 1e-3,
            _ => random_wrench(&mut rng, 1e-2),
        };
        let a = allocator.allocate(&wrench, &mut f).unwrap();
        worst_iterations = worst_iterations.max(allocator.last_iterations());
        let r = reference.allocate(&wrench, &mut g).unwrap();
        assert!((a.scale - r.scale).abs() < 1e-12, "case {case}: {} vs {}", a.scale, r.scale);
        assert_within_bounds(&f, &up);
        if wrench.amax() > 0.0 {
            assert!(relative_residual(&w, &f, a.scale, &wrench) < 1e-12, "case {case}");
        }
        let (got, want) = (f.iter().sum::<f64>(), g.iter().sum::<f64>());
        assert!((got - want).abs() <= 1e-12 * want.max(1e-3), "case {case}: {got:e} vs {want:e}");
        for (j, c) in columns.iter().enumerate() {
            if c.amax() == 0.0 {
                assert_eq!(f[j], 0.0, "case {case}: a zero column is used");
            }
        }
        let b = free.allocate(&wrench, &mut f).unwrap();
        worst_iterations = worst_iterations.max(free.last_iterations());
        assert!((b.scale - r.scale).abs() < 1e-12, "case {case}, no cost");
        if wrench.amax() > 0.0 {
            assert!(relative_residual(&w, &f, b.scale, &wrench) < 1e-12, "case {case}, no cost");
        }
    }
    eprintln!("64 columns with duplicates and zeros: worst iterations {worst_iterations}");
}

#[test]
fn rank_deficient_and_tiny_layouts_terminate() {
    let column = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, -0.5);
    let w = Matrix6xX::from_columns(&[column, column, column]);
    let mut allocator = Allocator::new(w.clone(), vec![1.0, 2.0, 3.0], vec![3.0, 1.0, 2.0]).unwrap();
    let mut f = vec![0.0; 3];
    let a = allocator.allocate(&(column * 4.0), &mut f).unwrap();
    assert_eq!(a.scale, 1.0);
    assert_eq!(f, vec![0.0, 2.0, 2.0]);
    let a = allocator.allocate(&(column * 12.0), &mut f).unwrap();
    assert!((a.scale - 0.5).abs() < 1e-15);
    assert_eq!(f, vec![1.0, 2.0, 3.0]);
    let a = allocator.allocate(&Vector6::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0), &mut f).unwrap();
    assert_eq!((a.scale, f.clone()), (0.0, vec![0.0; 3]));
    assert!(missing_direction(&w).is_some());
    // No thrusters at all.
    let empty = Matrix6xX::zeros(0);
    let mut none = Allocator::new(empty.clone(), vec![], vec![]).unwrap();
    assert_eq!(none.allocate(&column, &mut []), Ok(Allocation { scale: 0.0 }));
    assert_eq!(missing_direction(&empty), Some(SignedAxis { axis: WrenchAxis::ForceX, positive: true }));
    assert_eq!(try_missing_direction(&empty), Ok(Some(SignedAxis { axis: WrenchAxis::ForceX, positive: true })));
}

#[test]
fn zero_wrench_gives_zero_thrust() {
    let w = wrench_matrix(&twelve_pairs());
    let mut allocator = Allocator::new(w.clone(), vec![1e-3; 12], vec![0.0; 12]).unwrap();
    let mut f = vec![1.0; 12];
    assert_eq!(allocator.allocate(&Vector6::zeros(), &mut f), Ok(Allocation { scale: 1.0 }));
    assert_eq!(f, vec![0.0; 12]);
}

#[test]
fn bad_inputs_are_errors() {
    let w = wrench_matrix(&twelve_pairs());
    let ok = || (vec![1e-3; 12], vec![1.0; 12]);
    let (u, c) = ok();
    assert!(matches!(
        Allocator::new(w.clone(), u[..11].to_vec(), c),
        Err(AllocationError::BadSize { what: "max_n", expected: 12, found: 11 })
    ));
    let (mut u, c) = ok();
    u[3] = 0.0;
    assert!(matches!(Allocator::new(w.clone(), u, c), Err(AllocationError::NonPositiveMax { index: 3, .. })));
    let (mut u, c) = ok();
    u[4] = f64::INFINITY;
    assert!(matches!(Allocator::new(w.clone(), u, c), Err(AllocationError::NonFinite { index: 4, .. })));
    let (u, mut c) = ok();
    c[5] = -1.0;
    assert!(matches!(Allocator::new(w.clone(), u, c), Err(AllocationError::NegativeCost { index: 5, .. })));
    let (u, mut c) = ok();
    c[6] = f64::NAN;
    assert!(matches!(Allocator::new(w.clone(), u, c), Err(AllocationError::NonFinite { index: 6, .. })));
    let mut bad = w.clone();
    bad[(2, 7)] = f64::NAN;
    let (u, c) = ok();
    assert!(matches!(Allocator::new(bad.clone(), u, c), Err(AllocationError::NonFinite { index: 44, .. })));
    assert!(matches!(try_missing_direction(&bad), Err(AllocationError::NonFinite { index: 44, .. })));
    assert_eq!(missing_direction(&bad).map(|d| d.to_string()).as_deref(), Some("+force x"));

    let (u, c) = ok();
    let mut allocator = Allocator::new(w.clone(), u, c).unwrap();
    let mut f = vec![1.0; 12];
    let wrench = Vector6::new(1e-4, f64::NAN, 0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        allocator.allocate(&wrench, &mut f),
        Err(AllocationError::NonFinite { what: "wrench component", index: 1 })
    );
    assert_eq!(f, vec![0.0; 12]);
    let wrench = Vector6::new(1e-4, 0.0, f64::NEG_INFINITY, 0.0, 0.0, 0.0);
    assert!(allocator.allocate(&wrench, &mut f).is_err());
    assert!(matches!(
        allocator.allocate(&Vector6::zeros(), &mut [0.0; 3]),
        Err(AllocationError::BadSize { expected: 12, found: 3, .. })
    ));
    let message = AllocationError::IterationLimit { limit: 7 }.to_string();
    assert_eq!(message, "simplex stopped at its iteration limit (7)");
}

/// Phase 1 then phase 2 of the internal simplex on min cᵀx subject to
/// A x = b, 0 ≤ x ≤ u; the optimum.
fn two_phase(lp: &mut BoundedSimplex, b: &Vector6<f64>, c: &[f64], upper: &[f64]) -> Result<f64, AllocationError> {
    let n = c.len();
    lp.start(b);
    lp.upper[..n].copy_from_slice(upper);
    lp.cost.fill(0.0);
    lp.cost[n..].fill(1.0);
    lp.optimise()?;
    assert!(lp.objective() < 1e-12, "infeasible test LP");
    lp.upper[n..].fill(0.0);
    lp.cost[..n].copy_from_slice(c);
    lp.cost[n..].fill(0.0);
    lp.optimise()?;
    Ok(lp.objective())
}

#[test]
fn classic_cycling_examples_terminate_at_their_optimum() {
    // Beale (1955) and Chvátal (1983, ch. 3) cycle under the textbook
    // largest-coefficient rule; slacks x1..x3, maximisation as min −cᵀx.
    let examples: [([[f64; 7]; 3], [f64; 7], f64); 2] = [
        (
            [
                [1.0, 0.0, 0.0, 0.25, -8.0, -1.0, 9.0],
                [0.0, 1.0, 0.0, 0.5, -12.0, -0.5, 3.0],
                [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0],
            ],
            [0.0, 0.0, 0.0, -0.75, 20.0, -0.5, 6.0],
            -1.25,
        ),
        (
            [
                [1.0, 0.0, 0.0, 0.5, -5.5, -2.5, 9.0],
                [0.0, 1.0, 0.0, 0.5, -1.5, -0.5, 1.0],
                [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0],
            ],
            [0.0, 0.0, 0.0, -10.0, 57.0, 9.0, 24.0],
            -1.0,
        ),
    ];
    for (rows, c, optimum) in examples {
        // `None`: the default switch to Bland's rule; `Some(usize::MAX)`: never.
        let rules = [None, Some(0), Some(1), Some(usize::MAX)];
        for (rule, slack_start) in rules.into_iter().flat_map(|r| [(r, false), (r, true)]) {
            let mut lp = BoundedSimplex::new(7);
            for (j, ((a, b), c)) in rows[0].iter().zip(&rows[1]).zip(&rows[2]).enumerate() {
                lp.set_column(j, &Vector6::new(*a, *b, *c, 0.0, 0.0, 0.0));
            }
            if let Some(bland_after) = rule {
                lp.bland_after = bland_after;
            }
            let b = Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
            let value = if slack_start {
                // The textbook start: the slacks basic (their columns are
                // the artificials' e₁..e₃, so B⁻¹ stays I), artificials out.
                lp.start(&b);
                lp.upper[..7].fill(f64::INFINITY);
                for i in 0..3 {
                    lp.basis[i] = i;
                    lp.status[i] = Status::Basic;
                    lp.x[i] = b[i];
                    lp.status[7 + i] = Status::Lower;
                    lp.x[7 + i] = 0.0;
                    lp.upper[7 + i] = 0.0;
                }
                lp.cost[..7].copy_from_slice(&c);
                lp.cost[7..].fill(0.0);
                lp.optimise().map(|()| lp.objective())
            } else {
                two_phase(&mut lp, &b, &c, &[f64::INFINITY; 7])
            };
            if rule == Some(usize::MAX) {
                // Pure Dantzig pricing cycles on Beale's example from the
                // slack basis; the cap stops it.
                if slack_start && optimum == -1.25 {
                    assert_eq!(value, Err(AllocationError::IterationLimit { limit: 750 }));
                }
            } else {
                let value = value.unwrap();
                assert!((value - optimum).abs() < 1e-12, "{rule:?}, slack start {slack_start}: {value} vs {optimum}");
            }
        }
    }
}

#[test]
fn pivot_rules_give_the_same_allocation() {
    let mut rng = Rng::new(7);
    for layout in [twelve_pairs(), corners8()] {
        let w = wrench_matrix(&layout);
        let n = w.ncols();
        let upper = vec![1e-3; n];
        let cost = random_isp_costs(&mut rng, n);
        let mut allocators: Vec<Allocator> = [0, BLAND_AFTER, usize::MAX]
            .iter()
            .map(|&bland_after| {
                let mut a = Allocator::new(w.clone(), upper.clone(), cost.clone()).unwrap();
                a.lp.bland_after = bland_after;
                a
            })
            .collect();
        let mut f = vec![0.0; n];
        for case in 0..100 {
            let wrench =
                if case % 2 == 0 { reachable_wrench(&mut rng, &w, &upper) } else { random_wrench(&mut rng, 5e-3) };
            let results: Vec<(f64, f64)> = allocators
                .iter_mut()
                .map(|a| {
                    let scale = a.allocate(&wrench, &mut f).unwrap().scale;
                    assert!(relative_residual(&w, &f, scale, &wrench) < 1e-12);
                    (scale, total_cost(&f, &cost))
                })
                .collect();
            for (scale, c) in &results[1..] {
                assert!((scale - results[0].0).abs() < 1e-12, "case {case}: {results:?}");
                assert!((c - results[0].1).abs() <= 1e-10 * results[0].1, "case {case}: {results:?}");
            }
        }
    }
}

#[test]
fn tiny_and_huge_wrenches_stay_exact() {
    let w = wrench_matrix(&twelve_pairs());
    let mut rng = Rng::new(8);
    let upper = vec![1e-3; 12];
    let cost = random_isp_costs(&mut rng, 12);
    let mut allocator = Allocator::new(w.clone(), upper.clone(), cost.clone()).unwrap();
    let mut f = vec![0.0; 12];
    for case in 0..50 {
        let tiny = reachable_wrench(&mut rng, &w, &upper) * 1e-9;
        let a = allocator.allocate(&tiny, &mut f).unwrap();
        assert_eq!(a.scale, 1.0);
        let residual = relative_residual(&w, &f, 1.0, &tiny);
        assert!(residual < 1e-12, "case {case}: tiny residual {residual:e}");
        let best = twelve_brute_force(&w, &upper, &cost, &tiny, 1e-12).unwrap();
        let got = total_cost(&f, &cost);
        assert!((got - best).abs() <= 1e-9 * best, "case {case}: cost {got:e} vs {best:e}");

        let huge = random_wrench(&mut rng, 1e3);
        let a = allocator.allocate(&huge, &mut f).unwrap();
        let expected = bisect(|t| twelve_brute_force(&w, &upper, &cost, &(huge * t), 1e-13).is_some());
        assert!((a.scale - expected).abs() <= 1e-9 * expected, "case {case}: {} vs {expected}", a.scale);
        let residual = relative_residual(&w, &f, a.scale, &huge) / a.scale;
        assert!(residual < 1e-12, "case {case}: huge residual {residual:e}");
    }
}

#[test]
fn wild_finite_inputs_do_not_panic() {
    let mut rng = Rng::new(6);
    let (mut worst_iterations, mut errors) = (0, 0);
    for case in 0..400 {
        let n = rng.below(21);
        let magnitude = |rng: &mut Rng, lo: f64, hi: f64| 10f64.powf(rng.range(lo, hi));
        let row_mag: Vec<f64> = (0..6).map(|_| magnitude(&mut rng, -4.0, 4.0)).collect();
        let mut w = Matrix6xX::zeros(n);
        for j in 0..n {
            let col_mag = magnitude(&mut rng, -4.0, 4.0);
            for i in 0..6 {
                w[(i, j)] = match rng.below(6) {
                    0 => 0.0,
                    _ => rng.range(-1.0, 1.0) * row_mag[i] * col_mag,
                };
            }
            if rng.below(8) == 0 && j > 0 {
                let previous = w.column(j - 1).into_owned();
                w.set_column(j, &previous);
            }
        }
        let upper: Vec<f64> = (0..n).map(|_| magnitude(&mut rng, -6.0, 3.0)).collect();
        let cost: Vec<f64> =
            (0..n).map(|_| if rng.below(4) == 0 { 0.0 } else { magnitude(&mut rng, -8.0, 2.0) }).collect();
        let checked = try_missing_direction(&w);
        if let Ok(missing) = checked {
            assert_eq!(missing_direction(&w), missing, "case {case}");
        }
        let mut allocator = Allocator::new(w.clone(), upper.clone(), cost).unwrap();
        let mut f = vec![0.0; n];
        for _ in 0..5 {
            let size = magnitude(&mut rng, -12.0, 12.0);
            let wrench = Vector6::from_fn(|_, _| if rng.below(3) == 0 { 0.0 } else { rng.range(-1.0, 1.0) * size });
            match allocator.allocate(&wrench, &mut f) {
                Ok(a) => {
                    worst_iterations = worst_iterations.max(allocator.last_iterations());
                    assert!((0.0..=1.0).contains(&a.scale), "case {case}: scale {}", a.scale);
                    assert_within_bounds(&f, &upper);
                    if wrench.amax() > 0.0 && a.scale > 0.0 {
                        // Relative to the wrench and the thrusts' own contributions.
                        let produced = &w * DVector::from_column_slice(&f);
                        let size = (&w.abs() * DVector::from_column_slice(&f)).amax() + a.scale * wrench.amax();
                        let miss = (0..6).map(|i| (produced[i] - a.scale * wrench[i]).abs()).fold(0.0, f64::max);
                        assert!(
                            miss <= 1e-9 * size,
                            "case {case}: residual {:e}\nW {w}\nu {upper:?}\nw {wrench}\nf {f:?} s {}",
                            miss / size,
                            a.scale
                        );
                    }
                }
                Err(e) => {
                    errors += 1;
                    assert!(f.iter().all(|&f| f == 0.0), "case {case}: {e} left thrusts");
                }
            }
        }
    }
    eprintln!("wild inputs: worst iterations {worst_iterations}, {errors} errors");
}
