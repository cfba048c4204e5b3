//! Arms with closed-form workspaces for the workspace and dexterity-map tests: a 2R with
//! joint limits and a Cartesian PPP arm.

#![allow(dead_code)] // each test file uses a part

use jointspace::Model;
use jointspace::model::{DhConvention, DhRow, DhTable, Drive, Joint, JointKind, Limits, ModelBuilder};
use jointspace::spatial::{Inertial, Pose, pose, transl};
use nalgebra::{Rotation3, Vector3};

/// A 2R arm (l₁, l₂ in m) with joint limits [lo, hi] (rad) on each joint.
pub fn limited_2r(l1: f64, l2: f64, limits: [(f64, f64); 2]) -> Model {
    let rows = vec![
        DhRow::revolute(0.0, 0.0, 0.0, 0.0).limits(limits[0].0, limits[0].1),
        DhRow::revolute(l1, 0.0, 0.0, 0.0).limits(limits[1].0, limits[1].1),
    ];
    DhTable::new(DhConvention::Modified, rows)
        .builder("limited2r")
        .unwrap()
        .tool(transl(l2, 0.0, 0.0))
        .build()
        .unwrap()
}

/// A Cartesian arm: prismatic joints along world x, y, z with travels [0, t_i] (m).
pub fn cartesian_ppp(travel: [f64; 3]) -> Model {
    let mut builder = ModelBuilder::new("ppp");
    let mut world = Rotation3::identity();
    for (i, axis) in [Vector3::x(), Vector3::y(), Vector3::z()].into_iter().enumerate() {
        // the joint's z along `axis`, given its parent's world rotation
        let target = Rotation3::rotation_between(&Vector3::z(), &axis).unwrap_or(Rotation3::identity());
        let local = world.inverse() * target;
        world = target;
        let joint = Joint {
            name: format!("slide{}", i + 1),
            kind: JointKind::Prismatic,
            parent: i.checked_sub(1),
            placement: pose(local, Vector3::zeros()),
            link_frame: Pose::identity(),
            limits: Limits::position(0.0, travel[i]),
            drive: Drive::default(),
        };
        builder = builder.joint(joint, Inertial::ZERO);
    }
    builder.build().unwrap()
}
