//! Dexterity over the workspace (Craig §8.x; Gosselin & Angeles 1991): manipulability,
//! condition number and smallest singular value per joint-space sample, aggregated per voxel
//! of a [`Workspace`], with the global conditioning index.

use nalgebra::{Matrix3, Matrix6, Matrix6xX};
use rayon::prelude::*;

use super::grid::{Slice, VoxelGrid};
use super::sampling::{CHUNK, Sampler, frame_for};
use super::workspace::Workspace;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::kinematics::{ReferenceFrame, jacobian};
use crate::model::Model;

/// Which rows of the tool Jacobian (aligned frame, [v; ω]) the dexterity measures use.
///
/// A planar arm (see [`super::reachable_workspace`]) uses its in-plane rows: the two linear
/// rows in the plane, and the angular row about the plane's normal for `Full`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MapRows {
    /// The linear rows (3 × n; 2 × n planar): w in m^k per joint unit, κ dimensionless.
    Position,
    /// The linear rows divided by a characteristic length L (m) and the angular rows
    /// (6 × n; 3 × n planar). κ of a Jacobian that mixes m/rad and rad/rad depends on L; L is
    /// then a design choice (e.g. the reach), and L = 1 m gives the raw Jacobian.
    Full {
        /// The characteristic length L, m (finite, > 0).
        length: f64,
    },
}

/// Dexterity at one configuration (see [`sample_dexterity`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleDexterity {
    /// w = σ₁ ⋯ σₖ (k = min(m, n)) = √det(J Jᵀ) when m ≤ n.
    pub manipulability: f64,
    /// κ = σ₁ / σₖ (infinite when σₖ = 0).
    pub condition: f64,
    /// σₖ, the smallest of the k singular values.
    pub sigma_min: f64,
}

/// Scratch for [`sample_dexterity`]: the kinematic buffers, the Jacobian and the task rows,
/// sized once from a model, with the model's plane when it is planar.
#[derive(Debug, Clone)]
pub struct DexterityScratch {
    data: Data,
    jacobian: Matrix6xX<f64>,
    task: Matrix6xX<f64>,
    axes: Matrix3<f64>,
    planar: bool,
}

impl DexterityScratch {
    /// Scratch for `model`.
    pub fn new(model: &Model) -> DexterityScratch {
        let frame = frame_for(model);
        DexterityScratch {
            data: Data::new(model),
            jacobian: Matrix6xX::zeros(model.dof()),
            task: Matrix6xX::zeros(model.dof()),
            axes: frame.axes,
            planar: frame.planar,
        }
    }
}

/// w, κ and σ_min of the task Jacobian (`rows` of the aligned-frame tool Jacobian) at `q`
/// (rad or m, length n), without allocating: σᵢ² are the eigenvalues of the m × m matrix
/// J Jᵀ, so σ_min carries an absolute error of about 1e-8 σ₁ (enough for maps; for directions
/// and ranks use [`super::dexterity`]). Errors on a bad `q` or `L`. Reference: Yoshikawa
/// (1985); Craig §8.x.
///
/// ```
/// use jointspace::{model::zoo, analysis::{sample_dexterity, DexterityScratch, MapRows}};
/// let arm = zoo::planar_2r(1.0, 0.5).unwrap();
/// let mut scratch = DexterityScratch::new(&arm);
/// let d = sample_dexterity(&arm, &mut scratch, &[0.3, 1.0], MapRows::Position).unwrap();
/// assert!((d.manipulability - 0.5 * 1.0f64.sin()).abs() < 1e-9); // l₁ l₂ |sin θ₂|
/// ```
pub fn sample_dexterity(
    model: &Model,
    scratch: &mut DexterityScratch,
    q: &[f64],
    rows: MapRows,
) -> Result<SampleDexterity> {
    jacobian(
        model,
        &mut scratch.data,
        q,
        ReferenceFrame::Aligned,
        &mut scratch.jacobian,
    )?;
    let (j, t, axes) = (&scratch.jacobian, &mut scratch.task, &scratch.axes);
    let n = model.dof();
    let scale = match rows {
        MapRows::Position => 1.0,
        MapRows::Full { length } if length.is_finite() && length > 0.0 => 1.0 / length,
        MapRows::Full { length } => {
            return Err(Error::invalid_argument(
                "length",
                format!("{length} m: the characteristic length must be finite and > 0"),
            ));
        }
    };
    let linear = if scratch.planar { 2 } else { 3 };
    // the angular rows along the bin axes: about the plane's normal only for a planar arm
    let angular: &[usize] = match (rows, scratch.planar) {
        (MapRows::Position, _) => &[],
        (MapRows::Full { .. }, true) => &[2],
        (MapRows::Full { .. }, false) => &[0, 1, 2],
    };
    let m = linear + angular.len();
    // task rows: the linear rows along the bin axes (/ L), then the angular ones
    for c in 0..n {
        let v = axes.tr_mul(&j.fixed_view::<3, 1>(0, c).into_owned()) * scale;
        let w = axes.tr_mul(&j.fixed_view::<3, 1>(3, c).into_owned());
        for r in 0..linear {
            t[(r, c)] = v[r];
        }
        for (r, &a) in angular.iter().enumerate() {
            t[(linear + r, c)] = w[a];
        }
    }
    let mut g = Matrix6::zeros();
    for a in 0..m {
        for b in 0..=a {
            let s: f64 = (0..n).map(|c| t[(a, c)] * t[(b, c)]).sum();
            g[(a, b)] = s;
            g[(b, a)] = s;
        }
    }
    // up to 3 rows, the 3 × 3 block's eigenvalues: the Puma's position map 25 % faster than
    // through the 6 × 6 (bench analysis). Padding zeros sort below every eigenvalue of the
    // PSD J Jᵀ, so they are not among the k largest.
    let mut eig = [0.0; 6];
    if m <= 3 {
        let block: Matrix3<f64> = g.fixed_view::<3, 3>(0, 0).into_owned();
        eig[..3].copy_from_slice(block.symmetric_eigenvalues().as_slice());
    } else {
        eig = g.symmetric_eigenvalues().into();
    }
    eig.sort_unstable_by(|a, b| b.total_cmp(a));
    let k = m.min(n);
    let sigma = |i: usize| eig[i].max(0.0).sqrt();
    let (largest, smallest) = (sigma(0), sigma(k - 1));
    Ok(SampleDexterity {
        manipulability: (0..k).map(sigma).product(),
        condition: if smallest > 0.0 {
            largest / smallest
        } else {
            f64::INFINITY
        },
        sigma_min: smallest,
    })
}

/// A per-voxel quantity of a [`DexterityMap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapQuantity {
    /// w = √det(J Jᵀ).
    Manipulability,
    /// 1/κ ∈ [0, 1] (1 isotropic, 0 singular): bounded where κ is not.
    InverseCondition,
    /// σ_min.
    SigmaMin,
}

/// How a voxel's samples are summarised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Statistic {
    /// The mean over the samples in the voxel (all IK branches, weighted by how often
    /// joint-space sampling reaches each).
    Mean,
    /// The largest value any sample in the voxel reached (grows with the sample count).
    Max,
}

/// Dexterity per voxel over the samples of a [`Workspace`] (see [`dexterity_map`]).
///
/// ```
/// use jointspace::{model::zoo, analysis::*};
/// let arm = zoo::planar_2r(1.0, 0.5).unwrap();
/// let options = WorkspaceOptions { samples: 100_000, voxel: Some(0.05), ..Default::default() };
/// let map = dexterity_map(&arm, &reachable_workspace(&arm, &options).unwrap(), MapRows::Position).unwrap();
/// let w = map.slice(2, 0.0, MapQuantity::Manipulability, Statistic::Max).unwrap();
/// assert!(w.values.iter().filter(|v| !v.is_nan()).all(|&v| v <= 0.5 + 1e-9)); // l₁ l₂
/// let good = map.well_conditioned_fraction(0.5, Statistic::Mean).unwrap();
/// assert!(good > 0.0 && good < 1.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DexterityMap {
    grid: VoxelGrid,
    counts: Vec<u32>,
    sums: Vec<[f64; 3]>,
    maxima: Vec<[f64; 3]>,
    sample_sums: [f64; 3],
    binned: u64,
}

/// Samples per merge: the chunks of a wave run in parallel, then add up in sample order, so
/// the floating-point sums are the same whatever the number of threads.
const WAVE: usize = 64 * CHUNK;

/// Evaluates [`sample_dexterity`] at every sample of `workspace` (the same configurations:
/// its seed and sample count; `model` must be the one it was made from) and aggregates the
/// values per voxel of its grid. Errors if the model has another number of joints or on a bad
/// `rows`. Reference: Gosselin & Angeles (1991) for the GCI.
///
/// ```
/// use jointspace::{model::zoo, analysis::*};
/// let arm = zoo::planar_2r(1.0, 0.5).unwrap();
/// let options = WorkspaceOptions { samples: 100_000, voxel: Some(0.05), ..Default::default() };
/// let ws = reachable_workspace(&arm, &options).unwrap();
/// let map = dexterity_map(&arm, &ws, MapRows::Position).unwrap();
/// let gci = map.global_conditioning_index();
/// assert!(gci > 0.0 && gci < 1.0);
/// ```
pub fn dexterity_map(model: &Model, workspace: &Workspace, rows: MapRows) -> Result<DexterityMap> {
    if model.dof() != workspace.dof() {
        return Err(Error::dimension(
            "model joints (workspace made from another model)",
            model.dof(),
            workspace.dof(),
        ));
    }
    let grid = workspace.grid().clone();
    let sampler = Sampler::new(model, workspace.seed());
    let samples = workspace.samples();
    let len = grid.len();
    let mut map = DexterityMap {
        counts: vec![0; len],
        sums: vec![[0.0; 3]; len],
        maxima: vec![[f64::NEG_INFINITY; 3]; len],
        sample_sums: [0.0; 3],
        binned: 0,
        grid,
    };
    let mut wave: Vec<(usize, [f64; 3])> = vec![(usize::MAX, [0.0; 3]); WAVE.min(samples)];
    for start in (0..samples).step_by(WAVE) {
        let count = WAVE.min(samples - start);
        let grid = &map.grid;
        wave[..count]
            .par_chunks_mut(CHUNK)
            .enumerate()
            .try_for_each_init(
                || (DexterityScratch::new(model), vec![0.0; model.dof()]),
                |(scratch, q), (c, records)| {
                    for (i, record) in records.iter_mut().enumerate() {
                        sampler.configuration((start + c * CHUNK + i) as u64, q);
                        let d = sample_dexterity(model, scratch, q, rows)?;
                        let voxel = grid.index_of(&scratch.data.tool_pose.translation.vector);
                        *record = (
                            voxel.unwrap_or(usize::MAX),
                            [d.manipulability, 1.0 / d.condition, d.sigma_min],
                        );
                    }
                    Ok::<(), Error>(())
                },
            )?;
        for &(k, values) in &wave[..count] {
            if k == usize::MAX {
                continue;
            }
            map.counts[k] += 1;
            map.binned += 1;
            for (i, &v) in values.iter().enumerate() {
                map.sums[k][i] += v;
                map.maxima[k][i] = map.maxima[k][i].max(v);
                map.sample_sums[i] += v;
            }
        }
    }
    Ok(map)
}

impl DexterityMap {
    /// The grid (the workspace's).
    pub fn grid(&self) -> &VoxelGrid {
        &self.grid
    }

    /// Samples per voxel.
    pub fn counts(&self) -> &[u32] {
        &self.counts
    }

    /// `quantity` summarised by `statistic` per voxel (length [`VoxelGrid::len`]), NaN in
    /// voxels no sample reached.
    pub fn values(&self, quantity: MapQuantity, statistic: Statistic) -> Vec<f64> {
        (0..self.counts.len())
            .map(|k| self.value(k, quantity, statistic))
            .collect()
    }

    fn value(&self, k: usize, quantity: MapQuantity, statistic: Statistic) -> f64 {
        let i = quantity as usize;
        match (self.counts[k], statistic) {
            (0, _) => f64::NAN,
            (c, Statistic::Mean) => self.sums[k][i] / c as f64,
            (_, Statistic::Max) => self.maxima[k][i],
        }
    }

    /// The layer of [`DexterityMap::values`] across grid axis `axis` holding coordinate
    /// `value` (m), as [`VoxelGrid::slice`] lays it out.
    pub fn slice(
        &self,
        axis: usize,
        value: f64,
        quantity: MapQuantity,
        statistic: Statistic,
    ) -> Result<Slice<f64>> {
        self.grid.slice(axis, value, &self.values(quantity, statistic))
    }

    /// The average of the per-voxel `statistic` of `quantity` over the workspace volume:
    /// Σ_occupied voxels value · v / Σ_occupied v (voxel-weighted: each part of the workspace
    /// counts by its volume, however often joint-space sampling reaches it). NaN if no voxel
    /// is occupied.
    pub fn volume_average(&self, quantity: MapQuantity, statistic: Statistic) -> f64 {
        let (sum, occupied) = (0..self.counts.len())
            .filter(|&k| self.counts[k] > 0)
            .fold((0.0, 0usize), |(s, n), k| {
                (s + self.value(k, quantity, statistic), n + 1)
            });
        sum / occupied as f64
    }

    /// The global conditioning index GCI = ∫_W (1/κ) dW / ∫_W dW (Gosselin & Angeles 1991),
    /// integrated over the workspace volume voxel by voxel (1/κ averaged over each voxel's
    /// samples): [`DexterityMap::volume_average`] of the mean inverse condition. In [0, 1], 1
    /// for an isotropic arm.
    pub fn global_conditioning_index(&self) -> f64 {
        self.volume_average(MapQuantity::InverseCondition, Statistic::Mean)
    }

    /// The mean of `quantity` over the binned joint-space samples (joint-space-weighted,
    /// unlike [`DexterityMap::volume_average`]). NaN if no sample was binned.
    pub fn joint_space_mean(&self, quantity: MapQuantity) -> f64 {
        self.sample_sums[quantity as usize] / self.binned as f64
    }

    /// The fraction of the workspace volume (occupied voxels) whose per-voxel `statistic` of
    /// 1/κ is at least `threshold` (in [0, 1]). Errors on a threshold outside [0, 1].
    pub fn well_conditioned_fraction(&self, threshold: f64, statistic: Statistic) -> Result<f64> {
        if !(0.0..=1.0).contains(&threshold) {
            return Err(Error::OutOfRange {
                name: "threshold on 1/κ".into(),
                value: threshold,
                lower: 0.0,
                upper: 1.0,
            });
        }
        let occupied = self.counts.iter().filter(|&&c| c > 0).count();
        let good = (0..self.counts.len())
            .filter(|&k| self.counts[k] > 0)
            .filter(|&k| self.value(k, MapQuantity::InverseCondition, statistic) >= threshold)
            .count();
        Ok(good as f64 / occupied as f64)
    }
}
