//! Visual geometry fixed to links (from URDF `<visual>`), kept for visualisation only: no
//! algorithm reads it, and a mesh file that cannot be found is never an error.

use std::path::PathBuf;

use crate::spatial::Pose;

/// The shape of a visual.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Geometry {
    /// A box with edge lengths (x, y, z), m, centred on its frame.
    Box {
        /// Edge lengths, m.
        size: [f64; 3],
    },
    /// A cylinder along its frame's z axis, centred on its frame.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length, m.
        length: f64,
    },
    /// A capsule along z: a cylinder of `length` with hemispherical caps.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the cylindrical part, m.
        length: f64,
    },
    /// A sphere centred on its frame.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A mesh file.
    Mesh {
        /// The file name as written in the description (`package://…`, relative or absolute).
        filename: String,
        /// The file it resolved to, `None` if it could not be found.
        path: Option<PathBuf>,
        /// Scale factors along x, y, z.
        scale: [f64; 3],
    },
}

/// A visual shape fixed to a link.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Visual {
    /// Name of the link (frame) it belongs to.
    pub link: String,
    /// The joint whose frame it is fixed to, `None` for the base.
    pub joint: Option<usize>,
    /// Pose of the shape in that joint frame (the base frame {0} for `None`).
    pub placement: Pose,
    /// The shape.
    pub geometry: Geometry,
    /// RGBA colour, each in [0, 1], if the description gives one.
    pub rgba: Option<[f64; 4]>,
}
