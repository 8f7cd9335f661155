//! The window's words for the fields of a study's request: its controls' labels, so a
//! refused study names the control to change ("x values = 1 is outside the allowed range").

use std::borrow::Cow;

use geardyn::request::{Field, Wording};

/// The labels of the controls that set a request's fields (the bifurcation panel's and the
/// map panel's).
#[derive(Debug, Clone, Copy, Default)]
pub struct Labels;

impl Wording for Labels {
    fn field(&self, field: Field) -> Cow<'static, str> {
        Cow::Borrowed(match field {
            Field::Param => "swept key",
            Field::From => "Ω from",
            Field::To => "Ω to",
            Field::Steps => "values",
            Field::Transient => "transient",
            Field::Record => "record",
            Field::Lyapunov => "λ periods",
            Field::Direction => "sweep",
            Field::Start => "start",
            Field::Period => "orbit period",
            Field::MaxPoints => "most points",
            Field::Step => "step",
            Field::X => "x",
            Field::XFrom => "x from",
            Field::XTo => "x to",
            Field::XSteps => "x values",
            Field::Y => "y",
            Field::YFrom => "y from",
            Field::YTo => "y to",
            Field::YSteps => "y values",
            Field::Seeds => "seeds",
            Field::Kind => "kind",
            Field::EntropyBox => "entropy box",
            Field::Shard => "shard",
            Field::Resume => "resume",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geardyn::request::{
        ContinuationRequest, CurvesRequest, MapRequest, Plane, Study, SweepRequest,
    };
    use geardyn::scenario::preset;

    /// A bad field of each study is worded with its control's label.
    #[test]
    fn a_refused_request_names_the_control() {
        let scenario = preset("regime-map").expect("preset");
        let worded = |e: geardyn::request::RequestError| e.worded(&Labels);
        let sweep = SweepRequest {
            steps: 1,
            ..SweepRequest::default()
        };
        assert_eq!(
            worded(sweep.plan(&scenario).expect_err("too few values")),
            "values = 1 is outside the allowed range [2, 100000]"
        );
        let continuation = ContinuationRequest {
            period: 0,
            ..ContinuationRequest::default()
        };
        assert_eq!(
            worded(continuation.plan(&scenario).expect_err("no period")),
            "orbit period = 0 is outside the allowed range [1, 64]"
        );
        let curves = CurvesRequest {
            seeds: 0,
            ..CurvesRequest::default()
        };
        assert_eq!(
            worded(curves.plan(&scenario).expect_err("no seeds")),
            "seeds = 0 is outside the allowed range [1, 100]"
        );
        let map = MapRequest {
            plane: Plane {
                x_steps: 1,
                ..Plane::default()
            },
            ..MapRequest::default()
        };
        assert!(
            worded(map.plan(&scenario).expect_err("one value"))
                .starts_with("x values = 1 is outside the allowed range")
        );
    }
}
