//! The reachable workspace WS₁ (Craig §8.2): the tool positions over joint space, estimated by
//! sampling joint space uniformly within the joint limits and binning the tool positions into
//! a [`VoxelGrid`].

use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

use nalgebra::Vector3;
use rayon::prelude::*;

use super::grid::{Slice, VoxelGrid};
use super::sampling::{BinFrame, CHUNK, Sampler, frame_for};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::kinematics::forward::forward_kinematics_unchecked;
use crate::model::Model;

/// How [`reachable_workspace`] samples and bins.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceOptions {
    /// Joint-space samples, ≥ 1 and ≤ 2³² − 1 (default 1,000,000).
    pub samples: usize,
    /// Seed of the generator (default 0); the result depends on it and nothing else.
    pub seed: u64,
    /// Voxel edge, m (default: the padded bounding box of the tool positions holds about
    /// `samples / 32` voxels, at most 1/8 of its largest side; ignored when `grid` is given).
    pub voxel: Option<f64>,
    /// A grid to bin into (default: one sized from the arm, see [`reachable_workspace`]).
    /// Samples outside it are counted in [`Workspace::outside`].
    pub grid: Option<VoxelGrid>,
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        WorkspaceOptions {
            samples: 1_000_000,
            seed: 0,
            voxel: None,
            grid: None,
        }
    }
}

/// The sampled reachable workspace: per voxel, how many samples put the tool there and the
/// first sample that did. Made by [`reachable_workspace`].
///
/// ```
/// use jointspace::{model::zoo, analysis::{reachable_workspace, WorkspaceOptions}};
/// let arm = zoo::planar_2r(1.0, 0.5).unwrap();
/// let options = WorkspaceOptions { samples: 50_000, voxel: Some(0.05), ..Default::default() };
/// let ws = reachable_workspace(&arm, &options).unwrap();
/// assert!(ws.volume_standard_error() < 0.01 * ws.reachable_volume());
/// assert_eq!(ws.convergence().last().unwrap().1, ws.reachable_volume());
/// let layer = ws.slice(2, 0.0).unwrap(); // the arm's plane: hit counts per cell
/// assert_eq!(layer.values.iter().filter(|&&c| c > 0).count(), ws.occupied_count());
/// // the sampled boundary: the outer circle (r ≈ 1.5 m) and the inner one (r ≈ 0.5 m)
/// assert!(ws.boundary().iter().all(|p| (p.norm() - 1.5).abs() < 0.1 || (p.norm() - 0.5).abs() < 0.1));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    grid: VoxelGrid,
    hits: Vec<u32>,
    first_hit: Vec<u64>,
    samples: usize,
    seed: u64,
    outside: u64,
    dof: usize,
}

/// Samples `options.samples` configurations uniformly within each joint's
/// [`crate::model::Joint::sample_range`] (its limits; ±π or ±1 m where unlimited) and counts
/// the tool positions (tool frame origin, world, m) per voxel.
///
/// The grid: `options.grid`, or one sized from the arm: the bounding box of the first 4096
/// samples, padded by 5 % of its largest side (then, if the run finds a tool position outside,
/// the run is repeated once on a grid covering every position, so none is dropped). A planar
/// arm (every axis that moves the tool parallel to one normal, every slide perpendicular to
/// it) gets one layer of square cells in its plane, and its volumes are areas (m²).
///
/// Runs over rayon in chunks of 4096 samples; the result depends on the seed only, not on the
/// number of threads. Errors on zero samples, a bad voxel, or a grid of more than
/// [`super::grid::MAX_VOXELS`] voxels.
///
/// ```
/// use jointspace::{model::zoo, analysis::{reachable_workspace, WorkspaceOptions}};
/// let arm = zoo::planar_2r(1.0, 0.5).unwrap();
/// let options = WorkspaceOptions { samples: 200_000, voxel: Some(0.02), ..Default::default() };
/// let ws = reachable_workspace(&arm, &options).unwrap();
/// let exact = std::f64::consts::PI * (1.5f64.powi(2) - 0.5f64.powi(2)); // annulus, m²
/// assert!((ws.reachable_volume() / exact - 1.0).abs() < 0.05);
/// ```
pub fn reachable_workspace(model: &Model, options: &WorkspaceOptions) -> Result<Workspace> {
    if options.samples == 0 || options.samples > u32::MAX as usize {
        return Err(Error::invalid_argument(
            "samples",
            format!("{} samples: give between 1 and {}", options.samples, u32::MAX),
        ));
    }
    let sampler = Sampler::new(model, options.seed);
    let make = |grid: VoxelGrid| fresh(grid, options, model.dof());
    if let Some(grid) = &options.grid {
        let (workspace, _) = bin(model, &sampler, make(grid.clone()), None);
        return Ok(workspace);
    }
    let frame = frame_for(model);
    let pilot = options.samples.min(CHUNK);
    let (lo, hi) = bounds(model, &sampler, &frame, pilot);
    let grid = sized_grid(&frame, lo, hi, options)?;
    let (workspace, (lo, hi)) = bin(model, &sampler, make(grid), Some(&frame));
    if workspace.outside == 0 {
        return Ok(workspace);
    }
    let grid = sized_grid(&frame, lo, hi, options)?;
    Ok(bin(model, &sampler, make(grid), Some(&frame)).0)
}

/// A workspace on `grid` for [`bin`] to fill (its counts are allocated there).
fn fresh(grid: VoxelGrid, options: &WorkspaceOptions, dof: usize) -> Workspace {
    Workspace {
        hits: Vec::new(),
        first_hit: Vec::new(),
        grid,
        samples: options.samples,
        seed: options.seed,
        outside: 0,
        dof,
    }
}

/// The grid covering [lo, hi] (bin-frame coordinates) padded by 5 % of its largest side.
fn sized_grid(
    frame: &BinFrame,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    options: &WorkspaceOptions,
) -> Result<VoxelGrid> {
    let d = if frame.planar { 2 } else { 3 };
    let side = (0..d).map(|a| hi[a] - lo[a]).fold(0.0f64, f64::max).max(1e-6);
    let pad = Vector3::repeat(0.05 * side);
    let (lo, hi) = (lo - pad, hi + pad);
    let voxel = match options.voxel {
        Some(v) => v,
        None => {
            let measure: f64 = (0..d).map(|a| hi[a] - lo[a]).product();
            (measure / (options.samples as f64 / 32.0))
                .powf(1.0 / d as f64)
                .min(1.1 * side / 8.0)
        }
    };
    VoxelGrid::covering(frame.origin, frame.axes, lo, hi, voxel, frame.planar)
}

/// The tool position at sample `s`, with `q` and `data` as scratch.
#[inline]
fn tool_position(model: &Model, sampler: &Sampler, data: &mut Data, q: &mut [f64], s: u64) -> Vector3<f64> {
    sampler.configuration(s, q);
    forward_kinematics_unchecked(model, data, q);
    data.tool_pose.translation.vector
}

/// The bounding box (bin-frame coordinates) of the tool positions of samples 0..count.
fn bounds(model: &Model, sampler: &Sampler, frame: &BinFrame, count: usize) -> (Vector3<f64>, Vector3<f64>) {
    let (mut data, mut q) = (Data::new(model), vec![0.0; model.dof()]);
    let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for s in 0..count as u64 {
        let p = frame
            .axes
            .tr_mul(&(tool_position(model, sampler, &mut data, &mut q, s) - frame.origin));
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    (lo, hi)
}

/// Bins every sample into `workspace` (from [`fresh`]); returns it with the bounding box of all tool
/// positions in `frame`'s coordinates (empty when `frame` is `None`).
fn bin(
    model: &Model,
    sampler: &Sampler,
    mut workspace: Workspace,
    frame: Option<&BinFrame>,
) -> (Workspace, (Vector3<f64>, Vector3<f64>)) {
    let grid = &workspace.grid;
    let hits: Vec<AtomicU32> = (0..grid.len()).map(|_| AtomicU32::new(0)).collect();
    let first: Vec<AtomicU64> = (0..grid.len()).map(|_| AtomicU64::new(u64::MAX)).collect();
    let samples = workspace.samples;
    let empty = (
        0u64,
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    let (outside, lo, hi) = (0..samples.div_ceil(CHUNK))
        .into_par_iter()
        .map_init(
            || (Data::new(model), vec![0.0; model.dof()]),
            |(data, q), c| {
                let (mut outside, mut lo, mut hi) = empty;
                for s in (c * CHUNK) as u64..((c + 1) * CHUNK).min(samples) as u64 {
                    let p = tool_position(model, sampler, data, q, s);
                    match grid.index_of(&p) {
                        Some(k) => {
                            // integer sums and minima: the same whatever the order
                            hits[k].fetch_add(1, Ordering::Relaxed);
                            first[k].fetch_min(s, Ordering::Relaxed);
                        }
                        None => outside += 1,
                    }
                    if let Some(f) = frame {
                        let local = f.axes.tr_mul(&(p - f.origin));
                        lo = lo.inf(&local);
                        hi = hi.sup(&local);
                    }
                }
                (outside, lo, hi)
            },
        )
        .reduce(|| empty, |a, b| (a.0 + b.0, a.1.inf(&b.1), a.2.sup(&b.2)));
    workspace.hits = hits.into_iter().map(AtomicU32::into_inner).collect();
    workspace.first_hit = first.into_iter().map(AtomicU64::into_inner).collect();
    workspace.outside = outside;
    (workspace, (lo, hi))
}

impl Workspace {
    /// The grid the samples were binned into.
    pub fn grid(&self) -> &VoxelGrid {
        &self.grid
    }

    /// Hits per voxel (length [`VoxelGrid::len`]).
    pub fn hits(&self) -> &[u32] {
        &self.hits
    }

    /// The number of joint-space samples.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The seed the samples were drawn with.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The number of joints of the model sampled.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Samples whose tool position fell outside the grid (only with a grid given in the
    /// options; a grid sized from the arm covers every sample).
    pub fn outside(&self) -> u64 {
        self.outside
    }

    /// The number of voxels hit at least once.
    pub fn occupied_count(&self) -> usize {
        self.hits.iter().filter(|&&c| c > 0).count()
    }

    /// The reachable volume: occupied voxels × voxel volume, m³ (m² for a planar arm).
    ///
    /// Biased by the discretisation: a voxel the boundary crosses counts whole (an excess of
    /// the order of surface × voxel / 2), and voxels the samples missed count not at all (see
    /// [`Workspace::convergence`]).
    pub fn reachable_volume(&self) -> f64 {
        self.occupied_count() as f64 * self.grid.cell_measure()
    }

    /// The statistical standard error of [`Workspace::reachable_volume`], m³ (m²):
    /// SE² = v² f₁ (f₁ − 1) / (2 (f₂ + 1)), v the voxel volume and f_j the number of voxels hit
    /// exactly j times.
    ///
    /// If voxel k's count is Poisson with mean λₖ, it is occupied with probability 1 − e^{−λₖ},
    /// and the occupied count has variance Σₖ e^{−λₖ} (1 − e^{−λₖ}) ≈ the expected number of
    /// reachable voxels a run of this length misses — the "unseen species" of the sample. The
    /// bias-corrected Chao1 estimate f₁ (f₁ − 1) / (2 (f₂ + 1)) (Chao 1984) estimates that
    /// number from the rarely hit voxels, is never negative and, unlike the exact alternating
    /// series f₁ − f₂ + f₃ − … (unbiased, but every well-hit voxel adds ±1 of noise), is stable.
    ///
    /// It measures the seed-to-seed spread of the volume. It does not include the
    /// discretisation bias (boundary voxels count whole), nor the voxels so rarely reached
    /// that no run finds them.
    pub fn volume_standard_error(&self) -> f64 {
        let (mut once, mut twice) = (0u64, 0u64);
        for &c in &self.hits {
            match c {
                1 => once += 1,
                2 => twice += 1,
                _ => {}
            }
        }
        let (f1, f2) = (once as f64, twice as f64);
        let unseen = f1 * (f1 - 1.0).max(0.0) / (2.0 * (f2 + 1.0));
        self.grid.cell_measure() * unseen.sqrt()
    }

    /// The volume (m³, m² planar) seen after the first m samples of this run, at 20 sample
    /// counts m log-spaced from min(100, samples) to `samples`: pairs (m, volume), from the
    /// first sample that hit each voxel (the same grid throughout).
    pub fn convergence(&self) -> Vec<(usize, f64)> {
        let mut first: Vec<u64> = self
            .first_hit
            .iter()
            .copied()
            .filter(|&f| f != u64::MAX)
            .collect();
        first.sort_unstable();
        let (start, end) = (self.samples.min(100) as f64, self.samples as f64);
        let mut out: Vec<(usize, f64)> = Vec::with_capacity(20);
        for j in 0..20 {
            let m = (start * (end / start).powf(j as f64 / 19.0)).round() as usize;
            if out.last().is_some_and(|&(last, _)| last == m) {
                continue;
            }
            let occupied = first.partition_point(|&f| f < m as u64);
            out.push((m, occupied as f64 * self.grid.cell_measure()));
        }
        out
    }

    /// The hit counts of the layer of voxels that holds coordinate `value` (m) along grid axis
    /// `axis` (0, 1, 2: world x, y, z for a spatial grid; a planar grid has only the layer
    /// `axis = 2`, whatever `value`). See [`Slice`] for the image layout.
    pub fn slice(&self, axis: usize, value: f64) -> Result<Slice<u32>> {
        self.grid.slice(axis, value, &self.hits)
    }

    /// The centres (world, m) of the occupied voxels that have an empty face neighbour (or lie
    /// on the grid's edge): the sampled boundary of the workspace, in index order.
    pub fn boundary(&self) -> Vec<Vector3<f64>> {
        let dims = self.grid.dims();
        let axes = if self.grid.is_planar() { 2 } else { 3 };
        let occupied = |c: [usize; 3]| self.hits[self.grid.index(c)] > 0;
        (0..self.hits.len())
            .filter(|&k| self.hits[k] > 0)
            .filter(|&k| {
                let c = self.grid.coords(k);
                (0..axes).any(|a| {
                    let mut below = c;
                    let mut above = c;
                    below[a] = c[a].wrapping_sub(1);
                    above[a] = c[a] + 1;
                    c[a] == 0 || above[a] == dims[a] || !occupied(below) || !occupied(above)
                })
            })
            .map(|k| self.grid.center(k))
            .collect()
    }

    /// The centres (world, m) of every occupied voxel, in index order.
    pub fn occupied(&self) -> Vec<Vector3<f64>> {
        (0..self.hits.len())
            .filter(|&k| self.hits[k] > 0)
            .map(|k| self.grid.center(k))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::zoo;

    /// On a grid too small for the arm the samples outside are counted and their bounding box
    /// kept; the grid sized from that box covers every sample (the rerun of
    /// [`reachable_workspace`]).
    #[test]
    fn positions_outside_a_small_grid_size_the_rerun() {
        let arm = zoo::puma560().unwrap();
        let options = WorkspaceOptions {
            samples: 20_000,
            voxel: Some(0.05),
            ..Default::default()
        };
        let (frame, sampler) = (frame_for(&arm), Sampler::new(&arm, 0));
        let corner = Vector3::repeat(0.2);
        let small = VoxelGrid::covering(frame.origin, frame.axes, -corner, corner, 0.05, false).unwrap();
        let (ws, (lo, hi)) = bin(&arm, &sampler, fresh(small, &options, 6), Some(&frame));
        assert!(ws.outside > 0);
        assert_eq!(
            ws.outside + ws.hits.iter().map(|&c| c as u64).sum::<u64>(),
            20_000
        );
        let grid = sized_grid(&frame, lo, hi, &options).unwrap();
        assert_eq!(
            bin(&arm, &sampler, fresh(grid, &options, 6), Some(&frame))
                .0
                .outside,
            0
        );
    }
}
