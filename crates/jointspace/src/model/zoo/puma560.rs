//! Unimation Puma 560.
//!
//! Kinematic and dynamic parameters: P. Corke and B. Armstrong-Helouvry, "A search for
//! consensus among model parameters reported for the PUMA 560 robot", Proc. IEEE ICRA 1994,
//! pp. 1608–1613 (standard DH; link inertias about the centre of mass, principal axes along
//! the link frame; motor inertia, gear ratios, viscous and Coulomb friction on the motor side);
//! the shoulder height 26.45 in from the mounting surface and the joint limits (Wang & Chen,
//! IEEE Trans. RA 7(4), 1991) as in Robotics Toolbox for Python's `models.DH.Puma560`.
//! Link 1's mass is not known (Armstrong); its inertia about z is 0.35 kg·m².

use std::f64::consts::{FRAC_PI_2, PI};

use crate::error::Result;
use crate::model::{DhConvention, DhRow, DhTable, Drive, Model};

const DEG: f64 = PI / 180.0;
const INCH: f64 = 0.0254;

/// Motor-side parameters (Corke & Armstrong-Helouvry): rotor inertia Jm (kg·m²), gear ratio G,
/// motor viscous friction B (N·m·s/rad), Coulomb friction Tc⁺, Tc⁻ (N·m), referred to the joint.
fn drive(jm: f64, g: f64, b: f64, tc_pos: f64, tc_neg: f64) -> Drive {
    Drive {
        viscous: 0.0,
        coulomb_positive: g.abs() * tc_pos,
        coulomb_negative: g.abs() * tc_neg,
        rotor_inertia: jm,
        gear_ratio: g,
        motor_viscous: b,
        motor: None,
    }
}

fn table() -> DhTable {
    let rows = vec![
        DhRow::revolute(0.0, FRAC_PI_2, 26.45 * INCH, 0.0)
            .limits(-160.0 * DEG, 160.0 * DEG)
            .inertial(
                0.0,
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0, 0.0, 0.35, 0.0, 0.0, 0.0, 0.0],
            )
            .drive(drive(200e-6, -62.6111, 1.48e-3, 0.395, -0.435)),
        DhRow::revolute(0.4318, 0.0, 0.0, 0.0)
            .limits(-45.0 * DEG, 225.0 * DEG)
            .inertial(
                17.4,
                [-0.3638, 0.006, 0.2275],
                [0.13, 0.0, 0.0, 0.0, 0.524, 0.0, 0.0, 0.0, 0.539],
            )
            .drive(drive(200e-6, 107.815, 0.817e-3, 0.126, -0.071)),
        DhRow::revolute(0.0203, -FRAC_PI_2, 0.15005, 0.0)
            .limits(-225.0 * DEG, 45.0 * DEG)
            .inertial(
                4.8,
                [-0.0203, -0.0141, 0.070],
                [0.066, 0.0, 0.0, 0.0, 0.086, 0.0, 0.0, 0.0, 0.0125],
            )
            .drive(drive(200e-6, -53.7063, 1.38e-3, 0.132, -0.105)),
        DhRow::revolute(0.0, FRAC_PI_2, 0.4318, 0.0)
            .limits(-110.0 * DEG, 170.0 * DEG)
            .inertial(
                0.82,
                [0.0, 0.019, 0.0],
                [1.8e-3, 0.0, 0.0, 0.0, 1.3e-3, 0.0, 0.0, 0.0, 1.8e-3],
            )
            .drive(drive(33e-6, 76.0364, 71.2e-6, 11.2e-3, -16.9e-3)),
        DhRow::revolute(0.0, -FRAC_PI_2, 0.0, 0.0)
            .limits(-100.0 * DEG, 100.0 * DEG)
            .inertial(
                0.34,
                [0.0, 0.0, 0.0],
                [0.3e-3, 0.0, 0.0, 0.0, 0.4e-3, 0.0, 0.0, 0.0, 0.3e-3],
            )
            .drive(drive(33e-6, 71.923, 82.6e-6, 9.26e-3, -14.5e-3)),
        DhRow::revolute(0.0, 0.0, 0.0, 0.0)
            .limits(-266.0 * DEG, 266.0 * DEG)
            .inertial(
                0.09,
                [0.0, 0.0, 0.032],
                [0.15e-3, 0.0, 0.0, 0.0, 0.15e-3, 0.0, 0.0, 0.0, 0.04e-3],
            )
            .drive(drive(33e-6, 76.686, 36.7e-6, 3.96e-3, -10.5e-3)),
    ];
    DhTable::new(DhConvention::Standard, rows)
}

fn configurations(builder: crate::model::ModelBuilder) -> crate::model::ModelBuilder {
    builder
        .configuration("qr", &[0.0, FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0, 0.0])
        .configuration("qs", &[0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, 0.0])
        .configuration("qn", &[0.0, PI / 4.0, -PI, 0.0, PI / 4.0, 0.0])
}

/// The Puma 560 in standard DH, with dynamics, friction and motor parameters.
///
/// ```
/// let puma = jointspace::model::zoo::puma560().unwrap();
/// assert_eq!(puma.dof(), 6);
/// assert!(puma.configuration("qn").is_ok());
/// ```
pub fn puma560() -> Result<Model> {
    configurations(table().builder("puma560")?)
        .source("Corke & Armstrong-Helouvry, ICRA 1994 (kinematics, dynamics, motors); limits: Wang & Chen, IEEE T-RA 7(4) 1991")
        .build()
}

/// The same Puma 560 in Craig's modified DH, derived from the standard table by
/// [`DhTable::converted`] (inertias re-expressed in the modified link frames). Its
/// end-effector pose equals [`puma560`]'s at every q.
///
/// ```
/// let m = jointspace::model::zoo::puma560_modified().unwrap();
/// assert_eq!(m.dh().unwrap().convention, jointspace::model::DhConvention::Modified);
/// ```
pub fn puma560_modified() -> Result<Model> {
    let (table, base, tool) = table().converted(DhConvention::Modified);
    configurations(table.builder("puma560_modified")?.base(base).tool(tool))
        .source("Corke & Armstrong-Helouvry, ICRA 1994, converted to Craig's modified DH")
        .build()
}
