//! Length sum L and structural length index Q_L by hand (course §10, Craig §8.5), the
//! isotropic 2R of Salisbury & Craig, and boundary/interior singularities (Craig §5.8).

use std::f64::consts::{FRAC_PI_2, PI};

use jointspace::analysis::{
    IsotropyOptions, SingularityKind, SingularityOptions, TaskAxes, classify_singularity, dexterity,
    isotropic_configuration, length_sum, structural_length_index, structural_length_index_planar,
};
use jointspace::ik::{IkSolver, IkWorkspace};
use jointspace::model::{DhConvention, DhRow, DhTable, ModelBuilder, zoo};
use jointspace::{Data, Model, kinematics::forward_kinematics};

/// The 2R and 3R planar arms: L = l₁ (+ l₂) over the table, the last link in the tool.
#[test]
fn planar_length_sums() {
    let l = length_sum(&zoo::planar_2r(0.7, 0.4).unwrap()).unwrap();
    assert_eq!(l.terms, vec![0.0, 0.7]);
    assert!((l.total - 1.1).abs() < 1e-15 && (l.tool - 0.4).abs() < 1e-15);
    let l = length_sum(&zoo::planar_3r(1.0, 0.8, 0.3).unwrap()).unwrap();
    assert!((l.table - 1.8).abs() < 1e-15 && (l.total - 2.1).abs() < 1e-15);
    // the same 2R from a standard table: aₙ moves to the tool, the total stays l₁ + l₂
    let std = DhTable::new(
        DhConvention::Standard,
        vec![
            DhRow::revolute(0.7, 0.0, 0.0, 0.0),
            DhRow::revolute(0.4, 0.0, 0.0, 0.0),
        ],
    )
    .to_model("2r-std")
    .unwrap();
    let l = length_sum(&std).unwrap();
    assert!((l.table - 0.7).abs() < 1e-15 && (l.total - 1.1).abs() < 1e-15);
    // a negative length counts as material
    let neg = DhTable::new(
        DhConvention::Modified,
        vec![
            DhRow::revolute(0.0, 0.0, 0.0, 0.0),
            DhRow::revolute(-0.7, 0.0, -0.2, 1.0),
        ],
    )
    .to_model("neg")
    .unwrap();
    assert!((length_sum(&neg).unwrap().table - 0.9).abs() < 1e-15);
}

/// A Cartesian (PPP) arm of travels l: L = 3l, and with W = l³, Q_L = 3 (Craig §8.5).
#[test]
fn cartesian_arm_length_sum_and_index() {
    let l = 0.8;
    let rows = vec![
        DhRow::prismatic(0.0, 0.0, 0.0, 0.0).limits(0.0, l),
        DhRow::prismatic(0.0, -FRAC_PI_2, 0.0, -FRAC_PI_2).limits(0.0, l),
        DhRow::prismatic(0.0, -FRAC_PI_2, 0.0, 0.0).limits(0.0, l),
    ];
    let ppp = DhTable::new(DhConvention::Modified, rows)
        .to_model("ppp")
        .unwrap();
    let sum = length_sum(&ppp).unwrap();
    assert!((sum.table - 3.0 * l).abs() < 1e-15);
    assert!((structural_length_index(sum.total, l * l * l).unwrap() - 3.0).abs() < 1e-12);
    // unlimited travel has no length
    let open = DhTable::new(DhConvention::Modified, vec![DhRow::prismatic(0.0, 0.0, 0.0, 0.0)])
        .to_model("p")
        .unwrap();
    let err = length_sum(&open).unwrap_err().to_string();
    assert!(err.contains("joint 1") && err.contains("finite limits"), "{err}");
}

/// The Puma 560's published table (Corke & Armstrong-Helouvry 1994, the zoo's source):
/// d₁ = 26.45 in, a₂ = 0.4318, a₃ = 0.0203, d₃ = 0.15005, d₄ = 0.4318 m, the rest zero.
#[test]
fn puma_length_sum_by_hand() {
    let by_hand = 26.45 * 0.0254 + 0.4318 + 0.0203 + 0.15005 + 0.4318;
    for model in [zoo::puma560().unwrap(), zoo::puma560_modified().unwrap()] {
        let l = length_sum(&model).unwrap();
        assert!((l.table - by_hand).abs() < 1e-12, "{}: {}", model.name(), l.table);
        assert!(l.tool < 1e-12);
    }
    // without a table: the table derived from the axes (what Python's dh_table("modified") shows)
    let puma = zoo::puma560().unwrap();
    let mut b = ModelBuilder::new("puma-no-dh").tool(*puma.tool());
    for (i, j) in puma.joints().iter().enumerate() {
        b = b.joint(j.clone(), puma.link_inertial(i));
    }
    let bare: Model = b.build().unwrap();
    assert!(bare.dh().is_none());
    let l = length_sum(&bare).unwrap();
    assert!((l.total - by_hand).abs() < 1e-9, "derived: {:?}", l);
}

/// Craig's articulated example: two links l (a₂ = d₄ = l) sweep a ball of radius 2l, so
/// Q_L = 2l / ∛(4π(2l)³/3) ≈ 0.62; planar: the 2R's disc gives L/√A = 1/√π.
#[test]
fn articulated_structural_length_index() {
    let l = 0.5;
    let arm = ball_arm(l, 0.0);
    let sum = length_sum(&arm).unwrap();
    assert!((sum.total - 2.0 * l).abs() < 1e-15);
    let q = structural_length_index(sum.total, 4.0 / 3.0 * PI * (2.0 * l).powi(3)).unwrap();
    assert!((q - 0.6204).abs() < 1e-4, "{q}");
    let planar = structural_length_index_planar(2.0, PI * 4.0).unwrap();
    assert!((planar - 1.0 / PI.sqrt()).abs() < 1e-15);
    assert!(structural_length_index(1.0, 0.0).is_err());
    assert!(structural_length_index_planar(f64::NAN, 1.0).is_err());
}

/// A Puma-like arm with upper arm and forearm `l` and no offsets, tool `tool` along z₆.
pub fn ball_arm(l: f64, tool: f64) -> Model {
    let rows = vec![
        DhRow::revolute(0.0, 0.0, 0.0, 0.0),
        DhRow::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
        DhRow::revolute(l, 0.0, 0.0, 0.0),
        DhRow::revolute(0.0, -FRAC_PI_2, l, 0.0),
        DhRow::revolute(0.0, FRAC_PI_2, 0.0, 0.0),
        DhRow::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
    ];
    DhTable::new(DhConvention::Modified, rows)
        .builder("ball")
        .unwrap()
        .tool(jointspace::spatial::transl(0.0, 0.0, tool))
        .build()
        .unwrap()
}

/// Salisbury & Craig: the 2R with l₁ = √2 l₂ is isotropic (κ = 1) at θ₂ = ±135°.
#[test]
fn isotropic_2r() {
    let arm = zoo::planar_2r(2f64.sqrt() * 0.5, 0.5).unwrap();
    let opts = IsotropyOptions {
        axes: TaskAxes::parse("vx vy").unwrap(),
        ..Default::default()
    };
    let best = isotropic_configuration(&arm, &opts).unwrap();
    assert!(best.inverse_condition > 1.0 - 1e-9, "{best:?}");
    assert!((best.q[1].abs() - 0.75 * PI).abs() < 1e-4, "{best:?}");
    // the Jacobian there has equal singular values
    let d = dexterity(&arm, &mut Data::new(&arm), &best.q, opts.axes, 1e-9).unwrap();
    assert!((d.singular_values[0] - d.singular_values[1]).abs() < 1e-4);
}

/// Without l₁ = √2 l₂ there is no isotropic point: the search finds the best 1/κ of a dense
/// scan over θ₂ (κ of the 2R depends on θ₂ only), computed with `dexterity`.
#[test]
fn isotropy_search_matches_a_scan() {
    let arm = zoo::planar_2r(1.0, 0.3).unwrap();
    let axes = TaskAxes::parse("vx vy").unwrap();
    let mut data = Data::new(&arm);
    let scan = (0..=20000)
        .map(|k| {
            let t2 = -PI + 2.0 * PI * k as f64 / 20000.0;
            dexterity(&arm, &mut data, &[0.0, t2], axes, 1e-12)
                .unwrap()
                .isotropy
        })
        .fold(0.0, f64::max);
    let opts = IsotropyOptions {
        axes,
        ..Default::default()
    };
    let best = isotropic_configuration(&arm, &opts).unwrap();
    assert!(scan < 0.99);
    assert!(
        (best.inverse_condition - scan).abs() < 1e-6,
        "{} vs {scan}",
        best.inverse_condition
    );
    let bad = IsotropyOptions { length: 0.0, ..opts };
    assert!(isotropic_configuration(&arm, &bad).is_err());
}

fn classify(model: &Model, q: &[f64], axes: TaskAxes) -> jointspace::analysis::SingularityClass {
    let (solver, mut work) = (IkSolver::new(model), IkWorkspace::new(model));
    let opts = SingularityOptions {
        axes,
        ..Default::default()
    };
    classify_singularity(model, &solver, &mut work, q, &opts).unwrap()
}

/// The 2R stretched (θ₂ = 0) and folded (θ₂ = π, l₁ > l₂): boundary, the lost direction radial
/// and only one way reachable; folded with l₁ = l₂ the tool is at the disc's centre: interior.
#[test]
fn planar_2r_boundary_and_interior() {
    let axes = TaskAxes::parse("vx vy").unwrap();
    let arm = zoo::planar_2r(1.0, 0.6).unwrap();
    for t2 in [0.0, PI] {
        let c = classify(&arm, &[0.4, t2], axes);
        assert_eq!(c.kind, SingularityKind::Boundary, "θ₂ = {t2}: {c:?}");
        assert!(c.plus != c.minus);
        let radial = c.direction[0] * 0.4f64.cos() + c.direction[1] * 0.4f64.sin();
        assert!((radial.abs() - 1.0).abs() < 1e-9);
    }
    assert_eq!(classify(&arm, &[0.4, 1.0], axes).kind, SingularityKind::Regular);
    let equal = zoo::planar_2r(0.8, 0.8).unwrap();
    let c = classify(&equal, &[0.4, PI], axes);
    assert_eq!(c.kind, SingularityKind::Interior, "{c:?}");
}

/// The Puma 560 (tool at the wrist centre): the wrist singularity θ₅ = 0 is interior, the
/// elbow stretched (θ₃ = −atan2(d₄, a₃)) and the shoulder singularity (wrist centre at the
/// distance d₃ from axis 1, the inner cylinder) are on the boundary.
#[test]
fn puma_singularities() {
    let puma = zoo::puma560().unwrap();
    let all = TaskAxes::All;
    let wrist = classify(&puma, &[0.3, -0.5, 0.4, 0.2, 0.0, 0.1], all);
    assert_eq!(wrist.kind, SingularityKind::Interior, "{wrist:?}");
    let elbow = -(0.4318f64).atan2(0.0203);
    let c = classify(&puma, &[0.3, -0.5, elbow, 0.2, 0.7, 0.1], all);
    assert_eq!(c.kind, SingularityKind::Boundary, "{c:?}");
    // shoulder: with θ₁ = 0 the wrist centre's x is the signed reach r; find θ₂ with r = 0
    let mut data = Data::new(&puma);
    let mut x_at = |t2: f64| {
        forward_kinematics(&puma, &mut data, &[0.0, t2, -0.3, 0.2, 0.7, 0.1]).unwrap();
        data.tool_pose.translation.vector.x
    };
    let (mut lo, mut hi) = (0.0, PI);
    assert!(x_at(lo) > 0.0 && x_at(hi) < 0.0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if x_at(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    let c = classify(&puma, &[0.0, lo, -0.3, 0.2, 0.7, 0.1], all);
    assert_eq!(c.kind, SingularityKind::Boundary, "{c:?}");
    assert_eq!(
        classify(&puma, &[0.3, -0.5, 0.4, 0.2, 0.7, 0.1], all).kind,
        SingularityKind::Regular
    );
}
