//! Dubins and Reeds–Shepp against OMPL 2.0.1 (`scripts/oracles/car_paths_ompl.py` wrote the
//! fixture): 4,350 pairs, random and near-degenerate (coincident, pure rotation, collinear,
//! goal on a turning circle, 1e-9 offsets, headings at ±π). Lengths agree to 1e-9 and the
//! halfway states too; plus properties OMPL does not give: segment lengths sum to the
//! length, a sampled path ends at the goal, every Reeds–Shepp form is feasible.

use cfree::local::{dubins, reeds_shepp, DubinsSpace, ReedsSheppSpace};
use cfree::space::{angle_distance, Metric, Space};

fn rows() -> Vec<Vec<f64>> {
    let text = include_str!("data/car_paths_ompl.csv");
    text.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

#[test]
fn lengths_match_ompl_to_1e9() {
    let rows = rows();
    assert!(rows.len() > 4000);
    let mut bad = vec![];
    for r in &rows {
        let (a, b, rad) = (&r[0..3], &r[3..6], r[6]);
        let d = dubins(a, b, rad).length();
        let s = reeds_shepp(a, b, rad).length();
        if !close(d, r[7], 1e-9) || !close(s, r[8], 1e-9) {
            bad.push((a.to_vec(), b.to_vec(), rad, d, r[7], s, r[8]));
        }
    }
    assert!(
        bad.is_empty(),
        "{} of {} disagree, first: {:?}",
        bad.len(),
        rows.len(),
        &bad[..bad.len().min(3)]
    );
}

#[test]
fn halfway_states_match_ompl_or_lie_on_an_equally_short_path() {
    // Where two words tie (a goal straight behind: LSL and RSR mirror each other) OMPL and
    // cfree may take different ones; then the halfway state must still split the length.
    let (dsp, rsp) = (
        |r: f64| DubinsSpace::new(r, &[-100.0; 2], &[100.0; 2]).unwrap(),
        |r: f64| ReedsSheppSpace::new(r, &[-100.0; 2], &[100.0; 2]).unwrap(),
    );
    let (mut same, mut ties) = (0, 0);
    for r in rows() {
        let (a, b, rad) = (&r[0..3], &r[3..6], r[6]);
        let mut m = [0.0; 3];
        for k in [9, 12] {
            let (len, split) = if k == 9 {
                let s = dsp(rad);
                s.interpolate(a, b, 0.5, &mut m);
                (r[7], s.distance(a, &m) + s.distance(&m, b))
            } else {
                let s = rsp(rad);
                s.interpolate(a, b, 0.5, &mut m);
                (r[8], s.distance(a, &m) + s.distance(&m, b))
            };
            let err = (m[0] - r[k]).abs().max((m[1] - r[k + 1]).abs()).max(angle_distance(m[2], r[k + 2]));
            if err <= 1e-9 * (1.0 + len) {
                same += 1;
            } else {
                ties += 1;
                assert!(close(split, len, 1e-7), "{a:?} → {b:?} r={rad}: mid {m:?} splits {split} ≠ {len}");
            }
        }
    }
    assert!(same > 20 * ties, "{same} equal, {ties} ties");
}

#[test]
fn paths_are_consistent() {
    for r in rows() {
        let (a, b, rad) = (&r[0..3], &r[3..6], r[6]);
        let dp = dubins(a, b, rad);
        let sum: f64 = dp.segment_lengths().iter().sum();
        assert!(close(sum, dp.length(), 1e-12) && dp.segments.iter().all(|s| *s >= 0.0));
        let rp = reeds_shepp(a, b, rad);
        let sum: f64 = rp.segment_lengths().iter().map(|s| s.abs()).sum();
        assert!(close(sum, rp.length(), 1e-12) && rp.cusps() <= 2, "{}", rp.word_str());
        // Reeds–Shepp may reverse, so it is never longer than Dubins (away from OMPL's 1e-6
        // angle tolerance, which lets Dubins accept a near-empty path for a tiny offset).
        let far = (a[0] - b[0]).hypot(a[1] - b[1]) > 1e-3;
        assert!(
            !far || rp.length() <= dp.length() + 1e-9,
            "{a:?} → {b:?}: {} vs {}",
            rp.word_str(),
            dp.word_str()
        );
        // The end of each path is the goal (Dubins: away from the tolerance, as above).
        let mut ends = vec![rp.sample(a, 0.1).pop().unwrap()];
        if far {
            ends.push(dp.sample(a, 0.1).pop().unwrap());
        }
        for end in ends {
            let e = (end[0] - b[0]).abs().max((end[1] - b[1]).abs()).max(angle_distance(end[2], b[2]));
            assert!(e < 1e-7 * (1.0 + dp.length()), "{a:?} → {b:?} ends at {end:?}");
        }
    }
}

#[test]
fn sampled_states_are_at_most_step_apart_and_move_at_constant_speed() {
    let s = ReedsSheppSpace::new(0.5, &[-5.0, -5.0], &[5.0, 5.0]).unwrap();
    let d = DubinsSpace::new(0.5, &[-5.0, -5.0], &[5.0, 5.0]).unwrap();
    let (a, b) = ([0.0, 0.0, 0.0], [0.3, 1.1, 2.5]);
    for pts in [reeds_shepp(&a, &b, 0.5).sample(&a, 0.05), dubins(&a, &b, 0.5).sample(&a, 0.05)] {
        for w in pts.windows(2) {
            let chord = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
            assert!(chord <= 0.05 + 1e-12);
        }
    }
    // ρ(a, γ(t)) = t ρ(a, b) along the geodesic (Reeds–Shepp: up to ties between forms).
    for t in [0.1, 0.25, 0.5, 0.9] {
        let mut m = [0.0; 3];
        d.interpolate(&a, &b, t, &mut m);
        assert!(close(d.distance(&a, &m), t * d.distance(&a, &b), 1e-9));
        s.interpolate(&a, &b, t, &mut m);
        assert!(s.distance(&a, &m) <= t * s.distance(&a, &b) + 1e-9);
    }
    // Dubins is not symmetric, Reeds–Shepp is.
    assert!(!d.is_symmetric() && s.is_symmetric());
    assert!((d.distance(&a, &b) - d.distance(&b, &a)).abs() > 1e-3);
    assert!(close(s.distance(&a, &b), s.distance(&b, &a), 1e-12));
}

#[test]
fn every_reeds_shepp_family_occurs() {
    // Over the random pairs the shortest path takes every family at least once.
    let mut seen = std::collections::BTreeSet::new();
    for r in rows() {
        let p = reeds_shepp(&r[0..3], &r[3..6], r[6]);
        let letters: String = p.word_str().chars().filter(|c| c.is_alphabetic()).collect();
        seen.insert(letters);
    }
    for fam in ["LSL", "LSR", "LRL", "LRLR", "LRSL", "LSRL", "LRSR", "LRSLR"] {
        let mirrored: String = fam
            .chars()
            .map(|c| match c {
                'L' => 'R',
                'R' => 'L',
                c => c,
            })
            .collect();
        assert!(seen.contains(fam) || seen.contains(&mirrored), "{fam} never shortest: {seen:?}");
    }
}

#[test]
fn bad_spaces_are_named() {
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = DubinsSpace::new(r, &[0.0, 0.0], &[1.0, 1.0]).unwrap_err().to_string();
        assert!(e.contains("turning radius"), "{e}");
    }
    let e = ReedsSheppSpace::new(1.0, &[0.0], &[1.0, 1.0]).unwrap_err().to_string();
    assert!(e.contains("lower bounds"), "{e}");
    assert!(ReedsSheppSpace::new(1.0, &[1.0, 0.0], &[0.0, 1.0]).is_err());
}
