//! Uniform joint-space sampling for the workspace and its maps: a counter-based generator (so
//! any chunk of samples can be drawn by any thread, deterministically) and the detection of
//! planar arms (whose workspace is an area in their plane).

use nalgebra::{Matrix3, Vector3};

use crate::model::{JointKind, Model};

/// Samples per chunk of work: chunks, not threads, fix which samples go together, so a run
/// is the same for a given seed whatever the number of threads.
pub(crate) const CHUNK: usize = 4096;

/// Configuration s is q_i = lo_i + span_i · u(s n + i), with u(k) ∈ [0, 1) the k-th output of
/// SplitMix64 (Steele, Lea and Flood 2014) started at `seed`, computed directly from k.
#[derive(Debug, Clone)]
pub(crate) struct Sampler {
    lo: Vec<f64>,
    span: Vec<f64>,
    seed: u64,
}

impl Sampler {
    /// Uniform over each joint's [`crate::model::Joint::sample_range`].
    pub(crate) fn new(model: &Model, seed: u64) -> Sampler {
        let ranges: Vec<(f64, f64)> = model.joints().iter().map(|j| j.sample_range()).collect();
        Sampler {
            lo: ranges.iter().map(|r| r.0).collect(),
            span: ranges.iter().map(|r| r.1 - r.0).collect(),
            seed,
        }
    }

    /// Writes configuration `s` into `q` (length n).
    #[inline]
    pub(crate) fn configuration(&self, s: u64, q: &mut [f64]) {
        let n = self.lo.len() as u64;
        for (i, qi) in q.iter_mut().enumerate() {
            let k = s.wrapping_mul(n).wrapping_add(i as u64 + 1);
            let u =
                (splitmix(self.seed.wrapping_add(k.wrapping_mul(GOLDEN))) >> 11) as f64 / (1u64 << 53) as f64;
            *qi = self.lo[i] + self.span[i] * u;
        }
    }
}

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function.
#[inline]
fn splitmix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The frame samples are binned in: its origin (world, m) and axes (columns, world).
/// For a planar arm (see [`frame_for`]) the third axis is the plane's normal and the origin a
/// point of the plane; otherwise the world frame.
pub(crate) struct BinFrame {
    pub(crate) origin: Vector3<f64>,
    pub(crate) axes: Matrix3<f64>,
    pub(crate) planar: bool,
}

/// The arm is planar when every joint that moves the tool turns about axes parallel to one
/// direction n and slides perpendicular to it: then n · p_tool is the same at every q (a turn
/// about n keeps n · p, and later axes stay parallel or perpendicular to n), so the tool moves
/// in a plane. Checked on the joint frames at q = 0, which suffices for the same reason.
pub(crate) fn frame_for(model: &Model) -> BinFrame {
    let frames = model.joint_frames_at_zero();
    let mut revolute = Vec::new();
    let mut prismatic = Vec::new();
    let mut k = Some(model.tip());
    while let Some(i) = k {
        let z: Vector3<f64> = frames[i].rotation.matrix().column(2).into_owned();
        match model.joints()[i].kind {
            JointKind::Revolute => revolute.push(z),
            JointKind::Prismatic => prismatic.push(z),
        }
        k = model.joints()[i].parent;
    }
    let spatial = BinFrame {
        origin: Vector3::zeros(),
        axes: Matrix3::identity(),
        planar: false,
    };
    let normal = match revolute.first() {
        Some(&n) => n,
        None => {
            let p = prismatic[0];
            prismatic
                .iter()
                .map(|d| p.cross(d))
                .find(|c| c.norm() > 1e-6)
                .unwrap_or_else(|| perpendicular(&p))
                .normalize()
        }
    };
    let tol = 1e-9;
    if revolute.iter().any(|z| z.cross(&normal).norm() > tol)
        || prismatic.iter().any(|z| z.dot(&normal).abs() > tol)
    {
        return spatial;
    }
    let u = perpendicular(&normal);
    let origin = (frames[model.tip()] * model.tip_from_joint()).translation.vector;
    BinFrame {
        origin,
        axes: Matrix3::from_columns(&[u, normal.cross(&u), normal]),
        planar: true,
    }
}

/// A unit vector perpendicular to the unit vector `n`: world x with its n part removed, or
/// world y when n is along x.
fn perpendicular(n: &Vector3<f64>) -> Vector3<f64> {
    let x = Vector3::x();
    let base = if n.cross(&x).norm() > 0.1 { x } else { Vector3::y() };
    (base - n * n.dot(&base)).normalize()
}
