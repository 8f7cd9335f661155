//! The fields of the study requests, each named once ([`Field`]), and how a client words them
//! in its messages ([`Wording`]): the command line as its flags (`--x-steps`), the Python
//! package as its keywords (`x_steps`), the window as its controls' labels. A request's
//! errors name the field, never a client's spelling of it; each client words it its own way.

use std::borrow::Cow;

/// Declares [`Field`] with its names, one line a field.
macro_rules! fields {
    ($($(#[$doc:meta])* $variant:ident = $name:literal,)*) => {
        /// A field of a study request. Its [`Field::name`] is the request's field (the key of
        /// its JSON, a Python keyword); the command line's flag is the name in kebab case.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Field {
            $($(#[$doc])* $variant,)*
        }

        impl Field {
            /// Every field, in declaration order.
            pub const ALL: &'static [Self] = &[$(Self::$variant,)*];

            /// Its name in a request: `x_from`.
            #[must_use]
            pub fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $name,)*
                }
            }
        }
    };
}

fields! {
    /// The key a sweep or a continuation varies.
    Param = "param",
    /// The first value of a sweep or a continuation.
    From = "from",
    /// The last value of a sweep or a continuation.
    To = "to",
    /// The number of values of a sweep.
    Steps = "steps",
    /// Transient mesh periods.
    Transient = "transient",
    /// Recorded mesh periods.
    Record = "record",
    /// Mesh periods of the Lyapunov stretch.
    Lyapunov = "lyapunov",
    /// The direction of a sweep.
    Direction = "direction",
    /// How values or cells start.
    Start = "start",
    /// The period of a start orbit.
    Period = "period",
    /// The most points of a branch or a curve.
    MaxPoints = "max_points",
    /// A continuation's first step, or a curve's largest.
    Step = "step",
    /// What varies along x.
    X = "x",
    /// The first x value.
    XFrom = "x_from",
    /// The last x value.
    XTo = "x_to",
    /// The number of x values.
    XSteps = "x_steps",
    /// What varies along y.
    Y = "y",
    /// The first y value.
    YFrom = "y_from",
    /// The last y value.
    YTo = "y_to",
    /// The number of y values.
    YSteps = "y_steps",
    /// The number of seeds of the curves.
    Seeds = "seeds",
    /// The kind of special points the curves follow.
    Kind = "kind",
    /// The box side, in cells, of a basin picture's entropy.
    EntropyBox = "entropy_box",
    /// The shard a run computes.
    Shard = "shard",
    /// Whether a run resumes from its journal.
    Resume = "resume",
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How a client words a field in its messages.
pub trait Wording {
    /// The words for `field`: a flag, a keyword, a control's label.
    fn field(&self, field: Field) -> Cow<'static, str>;
}

/// The engine's own words: each field's [`Field::name`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Names;

impl Wording for Names {
    fn field(&self, field: Field) -> Cow<'static, str> {
        Cow::Borrowed(field.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_has_a_name_of_its_own() {
        let mut names: Vec<&str> = Field::ALL.iter().map(|f| f.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Field::ALL.len());
        assert_eq!(Names.field(Field::MaxPoints), "max_points");
    }
}
