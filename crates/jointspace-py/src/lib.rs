//! `jointspace._core`: the thin PyO3 binding of the jointspace crate.
//!
//! Each function converts its arguments, makes one core call and maps errors to the
//! exceptions of `jointspace.exceptions`. No numerics live here.

mod analysis;
mod batched;
mod contact;
mod control;
mod convert;
mod drives;
mod dynamics;
mod force_control;
mod ik;
mod ik_result;
mod kinematics;
mod model;
mod sim;
mod spatial;
mod trajectory;
mod urdf;
mod workspace;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<ik_result::PyIkSolution>()?;
    m.add_class::<ik_result::PyIkSolutions>()?;
    m.add_function(wrap_pyfunction!(model::zoo_model, m)?)?;
    m.add_function(wrap_pyfunction!(model::model_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(model::zoo_entries, m)?)?;
    m.add_function(wrap_pyfunction!(model::model_from_dh, m)?)?;
    m.add_function(wrap_pyfunction!(model::dh_convention, m)?)?;
    m.add_function(wrap_pyfunction!(urdf::model_from_urdf, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::change_jacobian_frame, m)?)?;
    spatial::register(m)?;
    trajectory::register(m)?;
    control::register(m)?;
    contact::register(m)?;
    analysis::register(m)?;
    force_control::register(m)?;
    drives::register(m)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate_batch, m)?)?;
    Ok(())
}
