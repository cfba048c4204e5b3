//! A model as text: exact JSON for pickling (Python's `pickle`, Dask) and files.

use super::Model;
use super::builder::{check_pose_finite, validate_inertial, validate_joint};
use crate::error::{Error, Result};

impl Model {
    /// The model as JSON: every parameter, names, frames, visuals and the DH table it came
    /// from; numbers round-trip exactly, so [`Model::from_json`] gives back an equal model.
    ///
    /// ```
    /// use jointspace::{Model, model::zoo};
    /// let puma = zoo::puma560().unwrap();
    /// assert_eq!(Model::from_json(&puma.to_json()).unwrap(), puma);
    /// ```
    pub fn to_json(&self) -> String {
        // Serialising plain data (strings, numbers, vectors) cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// A model from the text of [`Model::to_json`], checked as [`super::ModelBuilder::build`]
    /// checks a new one (tree order, unique names, limits, finite poses and inertias, the tip,
    /// frames and link names).
    pub fn from_json(text: &str) -> Result<Model> {
        let mut model: Model = serde_json::from_str(text)
            .map_err(|e| Error::invalid_model(format!("not a jointspace model's JSON: {e}")))?;
        let n = model.joints.len();
        if n == 0 || model.inertials.len() != n || model.link_names.len() != n + 1 || model.tip >= n {
            return Err(Error::invalid_model(format!(
                "model JSON is inconsistent: {n} joints, {} inertials, {} link names, tip {}",
                model.inertials.len(),
                model.link_names.len(),
                model.tip + 1
            )));
        }
        for (i, joint) in model.joints.iter().enumerate() {
            validate_joint(i, joint, &model.joints[..i])?;
            validate_inertial(i, joint, &model.inertials[i])?;
        }
        check_pose_finite("base", &model.base)?;
        check_pose_finite("tool", &model.tool)?;
        for frame in &model.frames {
            if frame.joint.is_some_and(|j| j >= n) {
                return Err(Error::invalid_model(format!(
                    "frame '{}' is fixed to a missing joint",
                    frame.name
                )));
            }
            check_pose_finite(&format!("frame '{}'", frame.name), &frame.placement)?;
        }
        if let Some(c) = model.configurations.iter().find(|c| c.q.len() != n) {
            return Err(Error::invalid_model(format!(
                "configuration '{}' has {} values for {n} joints",
                c.name,
                c.q.len()
            )));
        }
        model.tip_from_joint = model.joints[model.tip].link_frame * model.tool;
        Ok(model)
    }
}

/// JSON for a limit that may be unbounded: a number, or the strings "inf" / "-inf" (JSON has no
/// infinity).
pub(crate) mod unbounded {
    use serde::{Deserialize, Deserializer, Serializer};

    pub(crate) fn serialize<S: Serializer>(value: &f64, s: S) -> Result<S::Ok, S::Error> {
        match *value {
            f64::INFINITY => s.serialize_str("inf"),
            f64::NEG_INFINITY => s.serialize_str("-inf"),
            v => s.serialize_f64(v),
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Limit {
        Number(f64),
        Text(String),
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match Limit::deserialize(d)? {
            Limit::Number(v) => Ok(v),
            Limit::Text(t) if t == "inf" => Ok(f64::INFINITY),
            Limit::Text(t) if t == "-inf" => Ok(f64::NEG_INFINITY),
            Limit::Text(t) => Err(serde::de::Error::custom(format!(
                "limit {t:?}: expected a number, \"inf\" or \"-inf\""
            ))),
        }
    }
}
