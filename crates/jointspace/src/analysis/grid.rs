//! [`VoxelGrid`]: an axis-aligned grid of cubic voxels (or, for a planar arm, one layer of
//! square cells in the arm's plane) that workspace samples are binned into.

use nalgebra::{Matrix3, Vector3};

use crate::error::{Error, Result};

/// The most voxels a grid may have (2²⁴ ≈ 16.8 million: the workspace keeps 12 bytes per
/// voxel, a dexterity map 56 more).
pub const MAX_VOXELS: usize = 1 << 24;

/// A regular grid of cubic voxels of edge `voxel` (m), `dims = [nx, ny, nz]` of them, its
/// corner at `corner` (world, m) and its axes the columns of `axes` (world, orthonormal).
///
/// A spatial grid has the world axes. A planar grid (for an arm that moves in a plane) has
/// `dims[2] == 1`, its first two axes in the plane and its third along the plane's normal; a
/// point's normal coordinate is ignored, and a cell is a square of area `voxel²`.
/// Voxel k has coordinates (i, j, l) with k = i + nx (j + ny l).
///
/// ```
/// use jointspace::analysis::VoxelGrid;
/// use nalgebra::{Matrix3, Vector3};
/// let grid = VoxelGrid::new(Vector3::zeros(), Matrix3::identity(), 0.1, [10, 10, 10], false).unwrap();
/// let k = grid.index_of(&Vector3::new(0.05, 0.15, 0.95)).unwrap();
/// assert_eq!(grid.coords(k), [0, 1, 9]);
/// assert!((grid.center(k) - Vector3::new(0.05, 0.15, 0.95)).norm() < 1e-12);
/// assert_eq!(grid.index_of(&Vector3::new(1.2, 0.0, 0.0)), None);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelGrid {
    corner: Vector3<f64>,
    axes: Matrix3<f64>,
    voxel: f64,
    dims: [usize; 3],
    planar: bool,
}

impl VoxelGrid {
    /// A grid from its corner (world, m), axes (columns, world, orthonormal), voxel edge (m,
    /// finite and > 0) and dimensions (each ≥ 1; `dims[2] == 1` when `planar`). Errors on a bad
    /// voxel, axes that are not a rotation, or more than [`MAX_VOXELS`] voxels (the message
    /// gives the count and the smallest voxel edge that fits).
    pub fn new(
        corner: Vector3<f64>,
        axes: Matrix3<f64>,
        voxel: f64,
        dims: [usize; 3],
        planar: bool,
    ) -> Result<VoxelGrid> {
        check_voxel(voxel)?;
        if corner.iter().chain(axes.iter()).any(|v| !v.is_finite()) {
            return Err(Error::invalid_argument("grid", "corner and axes must be finite"));
        }
        let orthogonality = (axes.transpose() * axes - Matrix3::identity()).amax();
        if orthogonality > 1e-9 || axes.determinant() < 0.0 {
            return Err(Error::invalid_argument(
                "grid axes",
                format!("not a rotation (‖AᵀA − I‖max = {orthogonality:.1e} or det < 0)"),
            ));
        }
        if dims.contains(&0) || (planar && dims[2] != 1) {
            return Err(Error::invalid_argument(
                "grid dims",
                format!("{dims:?}: every dimension must be ≥ 1, and the third 1 for a planar grid"),
            ));
        }
        let count = dims.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d));
        match count {
            Some(c) if c <= MAX_VOXELS => Ok(VoxelGrid {
                corner,
                axes,
                voxel,
                dims,
                planar,
            }),
            _ => {
                let cells = dims.iter().map(|&d| d as f64).product::<f64>();
                let dim = if planar { 2.0 } else { 3.0 };
                let smallest = voxel * (cells / MAX_VOXELS as f64).powf(1.0 / dim);
                Err(Error::invalid_argument(
                    "voxel",
                    format!(
                        "{voxel} m makes a {} × {} × {} grid of {cells:.3e} voxels, more than the \
                         {MAX_VOXELS} allowed; use a voxel edge of at least {smallest:.3e} m",
                        dims[0], dims[1], dims[2]
                    ),
                ))
            }
        }
    }

    /// The grid that covers the box `[lo, hi]` (grid coordinates, m: `axesᵀ (p − origin)`,
    /// the third ignored when planar) with voxels of edge `voxel`, the box centred in it.
    pub(crate) fn covering(
        origin: Vector3<f64>,
        axes: Matrix3<f64>,
        lo: Vector3<f64>,
        hi: Vector3<f64>,
        voxel: f64,
        planar: bool,
    ) -> Result<VoxelGrid> {
        check_voxel(voxel)?;
        let mut dims = [1usize; 3];
        let mut start = Vector3::zeros();
        for a in 0..if planar { 2 } else { 3 } {
            let n = ((hi[a] - lo[a]) / voxel).floor() + 1.0;
            if !(n.is_finite() && n <= 1e12) {
                return Err(Error::invalid_argument(
                    "voxel",
                    format!("{voxel} m is too small for a reach of {} m", hi[a] - lo[a]),
                ));
            }
            dims[a] = n as usize;
            start[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * n * voxel;
        }
        VoxelGrid::new(origin + axes * start, axes, voxel, dims, planar)
    }

    /// The index of the voxel holding `p` (world, m), `None` outside the grid.
    #[inline]
    pub fn index_of(&self, p: &Vector3<f64>) -> Option<usize> {
        let local = self.axes.tr_mul(&(p - self.corner)) / self.voxel;
        let layers = if self.planar { 2 } else { 3 };
        let mut k = 0usize;
        let mut stride = 1usize;
        for a in 0..layers {
            let c = local[a].floor();
            if !(c >= 0.0 && c < self.dims[a] as f64) {
                return None;
            }
            k += c as usize * stride;
            stride *= self.dims[a];
        }
        Some(k)
    }

    /// The coordinates (i, j, l) of voxel `k` (k < [`VoxelGrid::len`]).
    pub fn coords(&self, k: usize) -> [usize; 3] {
        let [nx, ny, _] = self.dims;
        [k % nx, (k / nx) % ny, k / (nx * ny)]
    }

    /// The index of the voxel at coordinates `c` (each below its dimension).
    pub fn index(&self, c: [usize; 3]) -> usize {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// The centre of voxel `k` (world, m; in the plane for a planar grid).
    pub fn center(&self, k: usize) -> Vector3<f64> {
        let c = self.coords(k);
        let third = if self.planar { 0.0 } else { c[2] as f64 + 0.5 };
        let local = Vector3::new(c[0] as f64 + 0.5, c[1] as f64 + 0.5, third) * self.voxel;
        self.corner + self.axes * local
    }

    /// The number of voxels, nx · ny · nz.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// Whether the grid has no voxel (never: every dimension is ≥ 1).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The voxel edge, m.
    pub fn voxel(&self) -> f64 {
        self.voxel
    }

    /// The measure of one voxel: voxel³ (m³), or voxel² (m²) for a planar grid.
    pub fn cell_measure(&self) -> f64 {
        if self.planar {
            self.voxel * self.voxel
        } else {
            self.voxel.powi(3)
        }
    }

    /// `[nx, ny, nz]`.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// The corner of voxel (0, 0, 0), world, m.
    pub fn corner(&self) -> Vector3<f64> {
        self.corner
    }

    /// The grid axes (columns, world): the world axes for a spatial grid; for a planar grid two
    /// in-plane directions and the plane's normal.
    pub fn axes(&self) -> Matrix3<f64> {
        self.axes
    }

    /// Whether the grid is one layer of square cells in a plane.
    pub fn is_planar(&self) -> bool {
        self.planar
    }
}

/// One layer of a grid as an image: `values[r * width + c]` is the voxel in column c (along
/// the first image axis) and row r (along the second), row 0 at the low end.
///
/// The image axes are the two grid axes other than `axis` in increasing order ((y, z) for a
/// slice along x, (x, z) along y, (x, y) along z). `extent = [u_min, u_max, v_min, v_max]`
/// are the coordinates (m) of the image's edges along those axes, measured as `axis · p` for
/// a world point p (the world coordinates for a spatial grid), as matplotlib's `imshow`
/// takes them with `origin="lower"`.
///
/// ```
/// use jointspace::analysis::VoxelGrid;
/// use nalgebra::{Matrix3, Vector3};
/// let grid = VoxelGrid::new(Vector3::new(-1.0, 0.0, 0.0), Matrix3::identity(), 0.5, [4, 2, 3], false).unwrap();
/// let values: Vec<usize> = (0..grid.len()).collect();
/// let s = grid.slice(1, 0.7, &values).unwrap(); // the layer y ∈ [0.5, 1): image axes x, z
/// assert_eq!((s.width, s.height, s.value), (4, 3, 0.75));
/// assert_eq!(s.extent, [-1.0, 1.0, 0.0, 1.5]);
/// assert_eq!(s.values[4 + 1], grid.index([1, 1, 1])); // row 1 (z), column 1 (x)
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Slice<T> {
    /// The grid axis the slice is across (0, 1 or 2).
    pub axis: usize,
    /// The coordinate (m) of the layer's centre along `axis`.
    pub value: f64,
    /// Columns of the image.
    pub width: usize,
    /// Rows of the image.
    pub height: usize,
    /// `height × width` values, row-major.
    pub values: Vec<T>,
    /// `[u_min, u_max, v_min, v_max]`, m.
    pub extent: [f64; 4],
}

impl VoxelGrid {
    /// The layer of `values` (one per voxel) across grid axis `axis` that holds coordinate
    /// `value` (m, along the axis as `axis · p`). A planar grid has one layer, `axis = 2`, and
    /// `value` is then not used. Errors on an axis above 2, a non-finite value or one outside
    /// the grid (the message gives the grid's range).
    pub fn slice<T: Copy>(&self, axis: usize, value: f64, values: &[T]) -> Result<Slice<T>> {
        if values.len() != self.len() {
            return Err(Error::dimension("slice values", values.len(), self.len()));
        }
        if axis > 2 || (self.planar && axis != 2) {
            let allowed = if self.planar {
                "2 (planar grid)"
            } else {
                "0, 1 or 2"
            };
            return Err(Error::invalid_argument("axis", format!("{axis}: give {allowed}")));
        }
        let start = |a: usize| self.axes.column(a).dot(&self.corner);
        let layer = if self.planar {
            0.0
        } else {
            ((value - start(axis)) / self.voxel).floor()
        };
        if !(layer >= 0.0 && layer < self.dims[axis] as f64) {
            let end = start(axis) + self.dims[axis] as f64 * self.voxel;
            return Err(Error::OutOfRange {
                name: format!("slice value along grid axis {axis}"),
                value,
                lower: start(axis),
                upper: end,
            });
        }
        let (u, v) = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let (width, height) = (self.dims[u], self.dims[v]);
        let mut out = Vec::with_capacity(width * height);
        for r in 0..height {
            for c in 0..width {
                let mut coords = [0; 3];
                coords[axis] = layer as usize;
                coords[u] = c;
                coords[v] = r;
                out.push(values[self.index(coords)]);
            }
        }
        let edge = |a: usize, n: usize| start(a) + n as f64 * self.voxel;
        Ok(Slice {
            axis,
            value: if self.planar {
                start(2)
            } else {
                edge(axis, layer as usize) + 0.5 * self.voxel
            },
            width,
            height,
            values: out,
            extent: [edge(u, 0), edge(u, width), edge(v, 0), edge(v, height)],
        })
    }
}

fn check_voxel(voxel: f64) -> Result<()> {
    if !(voxel.is_finite() && voxel > 0.0) {
        return Err(Error::invalid_argument(
            "voxel",
            format!("{voxel} m: the voxel edge must be finite and > 0"),
        ));
    }
    Ok(())
}
