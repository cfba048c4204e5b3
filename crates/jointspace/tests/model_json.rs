//! `Model::to_json` / `Model::from_json`: every model round-trips to an equal one (the zoo with
//! its drives, unbounded limits and named frames; random DH arms), and damaged text is refused.

mod common;

use common::{Rng, random_dh_arm};
use jointspace::Model;
use jointspace::model::{DhConvention, zoo};

#[test]
fn every_zoo_model_and_random_arms_round_trip_exactly() {
    for name in zoo::names() {
        let model = zoo::by_name(name).unwrap();
        assert_eq!(Model::from_json(&model.to_json()).unwrap(), model, "{name}");
    }
    let mut rng = Rng::new(7);
    for n in 1..=7 {
        for convention in [DhConvention::Standard, DhConvention::Modified] {
            let (_, model) = random_dh_arm(&mut rng, n, convention);
            assert_eq!(Model::from_json(&model.to_json()).unwrap(), model);
        }
    }
}

#[test]
fn unbounded_limits_are_written_as_text_and_read_back() {
    let model = zoo::planar_2r(1.0, 0.5).unwrap();
    assert!(model.joints()[0].limits.effort.is_infinite());
    let text = model.to_json();
    assert!(text.contains("\"inf\""), "{text}");
    let back = Model::from_json(&text).unwrap();
    assert_eq!(back.joints()[0].limits, model.joints()[0].limits);
}

#[test]
fn damaged_text_is_refused_with_a_reason() {
    let text = zoo::puma560().unwrap().to_json();
    let not_json = Model::from_json("{").unwrap_err().to_string();
    assert!(not_json.contains("not a jointspace model"), "{not_json}");
    let loop_back = text.replacen("\"parent\":null", "\"parent\":3", 1);
    let err = Model::from_json(&loop_back).unwrap_err().to_string();
    assert!(err.contains("parent"), "{err}");
    let negative_mass = text.replacen("\"mass\":17.4", "\"mass\":-17.4", 1);
    let err = Model::from_json(&negative_mass).unwrap_err().to_string();
    assert!(err.contains("mass"), "{err}");
}
