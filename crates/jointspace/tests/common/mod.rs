//! What the integration tests share: one seeded generator ([`Rng`]) and one random-arm builder
//! ([`random_dh_arm`], with [`random_tree`] for a branching model and [`random_q`] for a
//! configuration inside the limits). Every test file starts with
//!
//! ```ignore
//! mod common;
//! use common::{Rng, random_dh_arm, random_q};
//! let mut rng = Rng::new(7); // one seed per test, so a failure reproduces
//! ```
//!
//! Property tests with shrinking use proptest instead; this generator is for loops over
//! random arms, where a strategy would have to build models.

#![allow(dead_code)] // each test file uses a part

use std::f64::consts::PI;

use jointspace::Model;
use jointspace::model::{DhConvention, DhRow, DhTable, Drive, Joint, JointKind, Limits, ModelBuilder};
use jointspace::spatial::{Inertial, Pose};
use nalgebra::{Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};

/// SplitMix64 (Steele, Lea and Flood 2014): small, seeded, and good enough for tests.
pub struct Rng(u64);

impl Rng {
    /// The generator for `seed`; equal seeds give equal sequences.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }

    /// An index uniform in 0..n (n > 0).
    pub fn index(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// One of `items`, each equally likely.
    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.index(items.len())]
    }

    /// `n` values uniform in [lo, hi).
    pub fn vector(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }

    /// A point uniform in the cube [−half, half)³.
    pub fn vector3(&mut self, half: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(-half, half),
            self.uniform(-half, half),
            self.uniform(-half, half),
        )
    }

    /// A uniformly distributed unit vector.
    pub fn unit_vector(&mut self) -> Vector3<f64> {
        let z = self.uniform(-1.0, 1.0);
        let phi = self.uniform(-PI, PI);
        let r = (1.0 - z * z).sqrt();
        Vector3::new(r * phi.cos(), r * phi.sin(), z)
    }

    /// A uniformly distributed rotation (Shoemake's random unit quaternion, Graphics Gems III).
    pub fn rotation(&mut self) -> Rotation3<f64> {
        let (u1, a, b) = (
            self.uniform(0.0, 1.0),
            self.uniform(0.0, 2.0 * PI),
            self.uniform(0.0, 2.0 * PI),
        );
        let (s, t) = ((1.0 - u1).sqrt(), u1.sqrt());
        let q = Quaternion::new(t * b.cos(), s * a.sin(), s * a.cos(), t * b.sin());
        UnitQuaternion::from_quaternion(q).to_rotation_matrix()
    }

    /// A random pose: a uniform rotation and a translation in [−half, half)³ (m).
    pub fn pose(&mut self, half: f64) -> Pose {
        Pose::from_parts(Translation3::from(self.vector3(half)), self.rotation())
    }

    /// A physically valid rigid body: a solid box of 0.5–5 kg and sides 0.05–0.4 m, turned by
    /// a random rotation, its centre of mass up to 0.2 m from the link origin in each axis.
    pub fn inertial(&mut self) -> Inertial {
        let body = Inertial::solid_box(
            self.uniform(0.5, 5.0),
            self.uniform(0.05, 0.4),
            self.uniform(0.05, 0.4),
            self.uniform(0.05, 0.4),
        )
        .rotated(self.rotation().matrix())
        .translated(self.vector3(0.2));
        body.check_physical().expect("a solid box is a physical body");
        body
    }

    /// Random friction and motor parameters (Coulomb friction with its signs, either gear
    /// direction).
    pub fn drive(&mut self) -> Drive {
        Drive {
            viscous: self.uniform(0.0, 0.5),
            coulomb_positive: self.uniform(0.0, 0.3),
            coulomb_negative: -self.uniform(0.0, 0.3),
            rotor_inertia: self.uniform(0.0, 1e-3),
            gear_ratio: self.uniform(-50.0, 50.0),
            motor_viscous: self.uniform(0.0, 1e-4),
            ..Drive::default()
        }
    }
}

/// A random serial arm of `n` joints in `convention`: random DH parameters (a, d in ±0.5 m,
/// α, θ in ±3 rad), about a third of the joints prismatic and, for n ≥ 2, at least one joint of
/// each kind; each link a random physical body with a random drive. No limits, base or tool:
/// the table is the whole model (add a base with `table.builder(name)?.base(rng.pose(0.3))`).
pub fn random_dh_arm(rng: &mut Rng, n: usize, convention: DhConvention) -> (DhTable, Model) {
    let mut kinds: Vec<JointKind> = (0..n)
        .map(|_| {
            if rng.chance(1.0 / 3.0) {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            }
        })
        .collect();
    if n >= 2 && kinds.iter().all(|&k| k == kinds[0]) {
        let i = rng.index(n);
        kinds[i] = match kinds[i] {
            JointKind::Revolute => JointKind::Prismatic,
            JointKind::Prismatic => JointKind::Revolute,
        };
    }
    let rows = kinds
        .into_iter()
        .map(|kind| {
            let (a, alpha, d, theta) = (
                rng.uniform(-0.5, 0.5),
                rng.uniform(-3.0, 3.0),
                rng.uniform(-0.5, 0.5),
                rng.uniform(-3.0, 3.0),
            );
            let row = match kind {
                JointKind::Revolute => DhRow::revolute(a, alpha, d, theta),
                JointKind::Prismatic => DhRow::prismatic(a, alpha, d, theta),
            };
            DhRow {
                inertial: rng.inertial(),
                drive: rng.drive(),
                ..row
            }
        })
        .collect();
    let table = DhTable::new(convention, rows);
    let model = table.to_model("random").expect("a random DH arm builds");
    (table, model)
}

/// A branching tree 0 → 1 → {2, 3 → 4 (tip)}: random placements, joint 3 prismatic, the others
/// revolute, random bodies and drives, no limits.
pub fn random_tree(rng: &mut Rng) -> Model {
    let parents = [None, Some(0), Some(1), Some(1), Some(3)];
    let mut builder = ModelBuilder::new("tree");
    for (i, &parent) in parents.iter().enumerate() {
        let joint = Joint {
            name: format!("j{i}"),
            kind: if i == 3 {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            },
            parent,
            placement: rng.pose(0.4),
            link_frame: Pose::identity(),
            limits: Limits::default(),
            drive: rng.drive(),
        };
        builder = builder.joint(joint, rng.inertial());
    }
    builder.build().expect("the random tree builds")
}

/// A configuration inside the model's limits: revolute joints within their limits and
/// [−π, π), prismatic ones within their limits and [−1, 1) m.
pub fn random_q(rng: &mut Rng, model: &Model) -> Vec<f64> {
    model
        .joints()
        .iter()
        .map(|j| {
            let reach = if j.kind == JointKind::Prismatic { 1.0 } else { PI };
            rng.uniform(j.limits.lower.max(-reach), j.limits.upper.min(reach))
        })
        .collect()
}

/// A controller that always commands the same torques (a test double for the simulator).
#[derive(Clone)]
pub struct Constant(pub Vec<f64>);

impl jointspace::control::Controller for Constant {
    fn name(&self) -> &'static str {
        "test-constant"
    }
    fn check(&self, _: &Model) -> jointspace::Result<()> {
        Ok(())
    }
    fn torque(
        &mut self,
        _: f64,
        _: &jointspace::control::Sensed<'_>,
        _: &jointspace::control::Reference,
        _: &[f64],
        tau: &mut [f64],
        _: &mut [f64],
    ) -> jointspace::Result<()> {
        tau.copy_from_slice(&self.0);
        Ok(())
    }
    fn boxed_clone(&self) -> Box<dyn jointspace::control::Controller> {
        Box::new(self.clone())
    }
}
