//! Property tests for every space: metric axioms, geodesic interpolation, sampling bounds,
//! and the named rigid-body spaces against the generic compound.

use super::*;
use proptest::prelude::*;
use std::f64::consts::PI;

/// Tolerance on the triangle inequality and on distances along geodesics.
const TOL: f64 = 1e-9;

fn spaces() -> Vec<Box<dyn Space>> {
    let lo = [-1.0, 0.0, 2.0];
    let hi = [1.0, 3.0, 2.5];
    vec![
        Box::new(RealVector::new(&lo, &hi, 1.0).unwrap()),
        Box::new(RealVector::new(&lo, &hi, 2.0).unwrap()),
        Box::new(RealVector::new(&lo, &hi, f64::INFINITY).unwrap()),
        Box::new(RealVector::new(&lo, &hi, 3.5).unwrap()),
        Box::new(So2),
        Box::new(So3),
        Box::new(Se2::new(&[0.0, 0.0], &[1.0, 2.0]).unwrap()),
        Box::new(Se3::with_weights(&[0.0; 3], &[1.0, 1.0, 2.0], 2.0, 0.5).unwrap()),
        Box::new(
            Compound::new(
                vec![
                    (Box::new(RealVector::new(&[0.0, 0.0], &[1.0, 1.0], 1.0).unwrap()), 2.0),
                    (Box::new(So2), 0.5),
                    (Box::new(So3), 1.0),
                ],
                2.0,
            )
            .unwrap(),
        ),
        Box::new(Compound::new(vec![(Box::new(So2), 1.0), (Box::new(So2), 3.0)], 1.0).unwrap()),
        Box::new(
            Compound::new(
                vec![(Box::new(So3), 1.0), (Box::new(RealVector::unit_cube(2).unwrap()), 0.0)],
                3.0,
            )
            .unwrap(),
        ),
        Box::new(
            Compound::new(
                vec![(Box::new(Se2::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap()), 1.0), (Box::new(So2), 2.0)],
                f64::INFINITY,
            )
            .unwrap(),
        ),
    ]
}

fn config(space: &dyn Space, u: &[f64]) -> Vec<f64> {
    let mut q = vec![0.0; space.dim()];
    space.map_unit(&u[..space.unit_dim()], &mut q);
    q
}

fn unit_vec() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.0f64..1.0, 12)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn metric_axioms(ua in unit_vec(), ub in unit_vec(), uc in unit_vec()) {
        for s in spaces() {
            let (a, b, c) = (config(s.as_ref(), &ua), config(s.as_ref(), &ub), config(s.as_ref(), &uc));
            let (ab, ba, bc, ac) = (s.distance(&a, &b), s.distance(&b, &a), s.distance(&b, &c), s.distance(&a, &c));
            prop_assert!(ab >= 0.0, "{}: negative distance", s.name());
            prop_assert!(s.distance(&a, &a).abs() <= 1e-12, "{}: d(a,a) = {}", s.name(), s.distance(&a, &a));
            prop_assert!((ab - ba).abs() <= 1e-12, "{}: asymmetric {} vs {}", s.name(), ab, ba);
            prop_assert!(ac <= ab + bc + TOL, "{}: triangle {} > {} + {}", s.name(), ac, ab, bc);
            prop_assert!(ab <= s.max_extent() + TOL, "{}: {} beyond max extent {}", s.name(), ab, s.max_extent());
        }
    }

    #[test]
    fn interpolation_is_a_constant_speed_geodesic(ua in unit_vec(), ub in unit_vec()) {
        for s in spaces() {
            let (a, b) = (config(s.as_ref(), &ua), config(s.as_ref(), &ub));
            let d = s.distance(&a, &b);
            let mut g = vec![0.0; s.dim()];
            s.interpolate(&a, &b, 0.0, &mut g);
            prop_assert!(s.distance(&g, &a) <= TOL, "{}: γ(0) ≠ a", s.name());
            s.interpolate(&a, &b, 1.0, &mut g);
            prop_assert!(s.distance(&g, &b) <= TOL, "{}: γ(1) ≠ b", s.name());
            let mut last = 0.0;
            for k in 1..=10 {
                let t = k as f64 / 10.0;
                s.interpolate(&a, &b, t, &mut g);
                prop_assert!(s.satisfies_bounds(&g), "{}: γ({}) out of bounds", s.name(), t);
                let dt = s.distance(&a, &g);
                prop_assert!(dt + TOL >= last, "{}: distance not monotone at t={}", s.name(), t);
                prop_assert!((dt - t * d).abs() <= TOL * (1.0 + d), "{}: ρ(a,γ({})) = {} ≠ {}", s.name(), t, dt, t * d);
                prop_assert!((s.distance(&g, &b) - (1.0 - t) * d).abs() <= TOL * (1.0 + d));
                last = dt;
            }
        }
    }

    #[test]
    fn sampling_stays_in_bounds(u in unit_vec()) {
        for s in spaces() {
            let q = config(s.as_ref(), &u);
            prop_assert!(s.satisfies_bounds(&q), "{}: sample {:?} out of bounds", s.name(), q);
            prop_assert!(s.check(&q).is_ok());
        }
    }

    #[test]
    fn enforce_bounds_brings_back(raw in prop::collection::vec(-20.0f64..20.0, 12)) {
        for s in spaces() {
            let mut q = raw[..s.dim()].to_vec();
            s.enforce_bounds(&mut q);
            prop_assert!(s.satisfies_bounds(&q), "{}: {:?} still out of bounds", s.name(), q);
            let before = q.clone();
            s.enforce_bounds(&mut q);
            prop_assert!(s.distance(&q, &before) <= 1e-12, "{}: enforce_bounds not idempotent", s.name());
        }
    }

    #[test]
    fn so2_accepts_any_angle(a in -50.0f64..50.0, b in -50.0f64..50.0) {
        let d = So2.distance(&[a], &[b]);
        let (wa, wb) = (wrap_angle(a), wrap_angle(b));
        prop_assert!((d - So2.distance(&[wa], &[wb])).abs() < 1e-9);
        prop_assert!((0.0..=PI).contains(&d));
        prop_assert!((-PI..PI).contains(&wa));
    }

    #[test]
    fn se2_equals_compound(ua in unit_vec(), ub in unit_vec(), wt in 0.0f64..5.0, wr in 0.0f64..5.0) {
        let se2 = Se2::with_weights(&[0.0, 0.0], &[2.0, 1.0], wt, wr).unwrap();
        let c = Compound::new(vec![(Box::new(RealVector::new(&[0.0, 0.0], &[2.0, 1.0], 2.0).unwrap()), wt), (Box::new(So2), wr)], 2.0).unwrap();
        let (a, b) = (config(&se2, &ua), config(&se2, &ub));
        prop_assert!((se2.distance(&a, &b) - c.distance(&a, &b)).abs() <= 1e-12);
        prop_assert!((se2.max_extent() - c.max_extent()).abs() <= 1e-12);
        prop_assert!((se2.extent_fraction(&a, &b) - c.extent_fraction(&a, &b)).abs() <= 1e-12);
        let (mut g1, mut g2) = (vec![0.0; 3], vec![0.0; 3]);
        se2.interpolate(&a, &b, 0.3, &mut g1);
        c.interpolate(&a, &b, 0.3, &mut g2);
        prop_assert!(se2.distance(&g1, &g2) <= 1e-12);
    }

    #[test]
    fn se3_equals_compound(ua in unit_vec(), ub in unit_vec(), wt in 0.0f64..5.0, wr in 0.0f64..5.0) {
        let se3 = Se3::with_weights(&[0.0; 3], &[1.0; 3], wt, wr).unwrap();
        let c = Compound::new(vec![(Box::new(RealVector::unit_cube(3).unwrap()), wt), (Box::new(So3), wr)], 2.0).unwrap();
        let (a, b) = (config(&se3, &ua), config(&se3, &ub));
        prop_assert!((se3.distance(&a, &b) - c.distance(&a, &b)).abs() <= 1e-12);
        prop_assert!((se3.extent_fraction(&a, &b) - c.extent_fraction(&a, &b)).abs() <= 1e-12);
        let mut g = vec![0.0; 7];
        let mut h = vec![0.0; 7];
        se3.interpolate(&a, &b, 0.7, &mut g);
        c.interpolate(&a, &b, 0.7, &mut h);
        prop_assert!(se3.distance(&g, &h) <= 1e-9);
    }

    #[test]
    fn quaternion_sign_is_irrelevant(ua in unit_vec(), ub in unit_vec()) {
        let (a, b) = (config(&So3, &ua), config(&So3, &ub));
        let nb: Vec<f64> = b.iter().map(|x| -x).collect();
        prop_assert!((So3.distance(&a, &b) - So3.distance(&a, &nb)).abs() <= 1e-12);
        prop_assert!(So3.distance(&b, &nb) <= 1e-12);
    }
}

#[test]
fn known_distances() {
    let r = |p| RealVector::new(&[0.0; 2], &[10.0; 2], p).unwrap();
    let (a, b) = ([1.0, 1.0], [4.0, 5.0]);
    assert_eq!(r(1.0).distance(&a, &b), 7.0);
    assert_eq!(r(2.0).distance(&a, &b), 5.0);
    assert_eq!(r(f64::INFINITY).distance(&a, &b), 4.0);
    assert!((r(3.0).distance(&a, &b) - (27.0f64 + 64.0).powf(1.0 / 3.0)).abs() < 1e-12);
    // SO(2): the short way across ±π.
    assert!((So2.distance(&[3.0], &[-3.0]) - (2.0 * PI - 6.0)).abs() < 1e-12);
    assert!((So2.distance(&[0.0], &[PI]) - PI).abs() < 1e-12);
    let mut g = [0.0];
    So2.interpolate(&[3.0], &[-3.0], 0.5, &mut g);
    assert!((g[0].abs() - PI).abs() < 1e-12, "midpoint of 3 and −3 is ±π, got {}", g[0]);
    // SO(3): 90° about z, and q ≡ −q.
    let id = [0.0, 0.0, 0.0, 1.0];
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let z90 = [0.0, 0.0, h, h];
    assert!((So3.distance(&id, &z90) - PI / 2.0).abs() < 1e-12);
    assert!((So3.distance(&id, &[1.0, 0.0, 0.0, 0.0]) - PI).abs() < 1e-12);
    assert!(So3.distance(&id, &[0.0, 0.0, 0.0, -1.0]) < 1e-15);
    // Tiny angles keep their digits (acos would return 0 or 2.1e-8 here).
    let e = 1e-10f64;
    let q = [0.0, 0.0, (e / 2.0).sin(), (e / 2.0).cos()];
    assert!((So3.distance(&id, &q) - e).abs() < 1e-20);
    // SE(2) with default weights: √(c_t·d² + c_r·θ²).
    let se2 = Se2::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap();
    let d = se2.distance(&[0.0, 0.0, 0.0], &[0.3, 0.4, 1.0]);
    assert!((d - (0.25f64 + 0.25).sqrt()).abs() < 1e-12);
}

#[test]
fn slerp_halfway_about_z() {
    let id = [0.0, 0.0, 0.0, 1.0];
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let mut g = [0.0; 4];
    So3.interpolate(&id, &[0.0, 0.0, h, h], 0.5, &mut g);
    let want = [0.0, 0.0, (PI / 8.0).sin(), (PI / 8.0).cos()];
    for k in 0..4 {
        assert!((g[k] - want[k]).abs() < 1e-12);
    }
    // Through the shorter arc when the dot product is negative.
    So3.interpolate(&id, &[0.0, 0.0, -h, -h], 0.5, &mut g);
    assert!((So3.distance(&g, &want) - 0.0).abs() < 1e-9);
}

#[test]
fn bad_input_is_named() {
    let e = RealVector::new(&[0.0, 1.0], &[1.0, 0.5], 2.0).unwrap_err().to_string();
    assert!(e.contains("bounds[1]") && e.contains("[1, 0.5]"), "{e}");
    let e = RealVector::new(&[f64::NAN], &[1.0], 2.0).unwrap_err().to_string();
    assert!(e.contains("lower[0]") && e.contains("NaN"), "{e}");
    let e = RealVector::new(&[0.0], &[1.0, 2.0], 2.0).unwrap_err().to_string();
    assert!(e.contains("same length"), "{e}");
    assert!(RealVector::new(&[], &[], 2.0).is_err());
    let e = RealVector::new(&[0.0], &[1.0], 0.5).unwrap_err().to_string();
    assert!(e.contains("p") && e.contains("0.5"), "{e}");
    assert!(RealVector::new(&[0.0], &[1.0], f64::NAN).is_err());
    let e = Compound::new(vec![(Box::new(So2), -1.0)], 2.0).unwrap_err().to_string();
    assert!(e.contains("weight[0]"), "{e}");
    assert!(Compound::new(vec![], 2.0).is_err());
    assert!(Se2::with_weights(&[0.0, 0.0], &[1.0, 1.0], f64::INFINITY, 1.0).is_err());
    assert!(Se3::new(&[0.0, 0.0], &[1.0, 1.0]).is_err());
    let e = So3.check(&[0.0, 0.0, 0.0, 2.0]).unwrap_err().to_string();
    assert!(e.contains("unit norm") && e.contains("norm 2"), "{e}");
    let e = So3.check(&[0.0, 0.0, f64::NAN, 1.0]).unwrap_err().to_string();
    assert!(e.contains("q[2]"), "{e}");
    let e = So2.check(&[0.0, 1.0]).unwrap_err().to_string();
    assert!(e.contains("dimension 1"), "{e}");
    let se3 = Se3::new(&[0.0; 3], &[1.0; 3]).unwrap();
    let e = se3.check(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.5]).unwrap_err().to_string();
    assert!(e.contains("q[3..7]"), "{e}");
    let c = Compound::new(vec![(Box::new(So2), 1.0), (Box::new(So3), 1.0)], 2.0).unwrap();
    let e = c.check(&[0.0, 0.0, 0.0, 0.0, 3.0]).unwrap_err().to_string();
    assert!(e.contains("offset 1"), "{e}");
}

#[test]
fn huge_and_degenerate_boxes() {
    let r = RealVector::new(&[-1e300, 5.0], &[1e300, 5.0], 2.0).unwrap();
    let mut q = [0.0; 2];
    r.map_unit(&[0.75, 0.3], &mut q);
    assert!(r.satisfies_bounds(&q) && q[1] == 5.0);
    assert_eq!(r.max_extent(), 2e300);
    assert!(r.check(&[f64::INFINITY, 5.0]).is_err());
}

/// Turning radii outside the range the car maths holds are errors naming the radius
/// (issue #22: ρ = 1e-155 gave a Dubins length of 0, a Dubins space of ρ = 1e-300 "solved"
/// with one state); at the boundaries the lengths are right.
#[test]
fn car_radii_outside_their_range_are_errors_and_the_boundaries_hold() {
    use crate::space::car::dubins::dubins;
    use crate::space::car::reeds_shepp::reeds_shepp;
    use crate::space::car::{check_radius_for, DubinsSpace, ReedsSheppSpace};
    let (a, b) = ([0.0, 0.0, 0.0], [5.0, 0.0, 0.0]);
    for r in [1e-155, 1e20, 0.0, -1.0, f64::NAN, f64::INFINITY, 5e-10, 5e10] {
        let e = check_radius_for(&a, &b, r).unwrap_err().to_string();
        assert!(e.contains("radius"), "{r}: {e}");
    }
    for r in [5.0 / 1e9, 5.0 / 1e-9, 1.0] {
        check_radius_for(&a, &b, r).unwrap();
        let (d, rs) = (dubins(&a, &b, r).length(), reeds_shepp(&a, &b, r).length());
        assert!(
            (d - 5.0).abs() < 1e-6 && (rs - 5.0).abs() < 1e-6,
            "radius {r}: dubins {d}, reeds-shepp {rs}"
        );
    }
    // A turn at the smallest radius: the length is at least the straight distance.
    let turned = [5.0, 0.0, 1.0];
    let r = 5.0 / 1e9;
    assert!(dubins(&a, &turned, r).length() >= 5.0 - 1e-9);
    assert!(DubinsSpace::new(1e-300, &[0.0, 0.0], &[10.0, 10.0]).unwrap_err().to_string().contains("radius"));
    assert!(ReedsSheppSpace::new(1e20, &[0.0, 0.0], &[10.0, 10.0])
        .unwrap_err()
        .to_string()
        .contains("radius"));
    DubinsSpace::new(1e-7, &[0.0, 0.0], &[10.0, 10.0]).unwrap();
}

/// A space from outside the crate ([`AnySpace::Custom`]) plans as the space it wraps: every
/// method delegates, so the same seed gives the same path (and the opaque-topology fallbacks
/// of a space that says nothing about its coordinates still plan).
#[test]
fn a_custom_space_plans_as_the_space_it_wraps() {
    use crate::plan::{plan, PlanOptions, Problem};
    #[derive(Debug, Clone)]
    struct Opaque(RealVector);
    impl Metric for Opaque {
        fn dim(&self) -> usize {
            self.0.dim()
        }
        fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
            self.0.distance(a, b)
        }
    }
    impl Space for Opaque {
        fn unit_dim(&self) -> usize {
            2
        }
        fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
            self.0.interpolate(a, b, t, out)
        }
        fn map_unit(&self, u: &[f64], out: &mut [f64]) {
            self.0.map_unit(u, out)
        }
        fn enforce_bounds(&self, q: &mut [f64]) {
            self.0.enforce_bounds(q)
        }
        fn satisfies_bounds(&self, q: &[f64]) -> bool {
            self.0.satisfies_bounds(q)
        }
        fn max_extent(&self) -> f64 {
            self.0.max_extent()
        }
        fn name(&self) -> String {
            "opaque".into()
        }
        fn boxed_clone(&self) -> Box<dyn Space> {
            Box::new(self.clone())
        }
    }
    let rv = RealVector::new(&[0.0, 0.0], &[1.0, 1.0], 2.0).unwrap();
    let wall = |q: &[f64]| !(q[0] > 0.45 && q[0] < 0.55 && q[1] < 0.8);
    let run = |space: AnySpace, planner: &str| {
        let o = PlanOptions {
            seed: 3,
            planner: planner.parse().unwrap(),
            max_iterations: 3000,
            ..Default::default()
        };
        plan(&Problem::new(space, &[0.1, 0.1], &[0.9, 0.1]), wall, &o).unwrap()
    };
    for planner in ["rrtconnect", "prm", "informedrrtstar", "kpiece"] {
        let a = run(AnySpace::Real(rv.clone()), planner);
        let b = run(AnySpace::Custom(Box::new(rv.clone())), planner);
        assert!(a.solved && a.path == b.path, "{planner}");
        let c = run(AnySpace::Custom(Box::new(Opaque(rv.clone()))), planner);
        assert!(c.solved && c.path.chunks(2).all(wall), "{planner}");
    }
}
