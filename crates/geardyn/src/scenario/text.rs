//! Values typed as text (`--set KEY=VALUE`, the window's boxes), read as their key's type.

use crate::schema::{Shape, Value};

use super::{Key, ScenarioError};

/// Longest piece of user text quoted back in a message.
const QUOTE_LIMIT: usize = 48;

/// User text as quoted in a one-line message: control characters escaped, long text cut.
#[must_use]
pub fn brief(text: &str) -> String {
    let escaped: String = text.chars().flat_map(char::escape_debug).collect();
    if escaped.chars().count() <= QUOTE_LIMIT {
        escaped
    } else {
        let cut: String = escaped.chars().take(QUOTE_LIMIT).collect();
        format!("{cut}…")
    }
}

/// Reads `KEY=VALUE`.
///
/// # Errors
/// No `=`, an unknown key, or a value [`parse_value`] refuses.
pub fn parse_assignment(assignment: &str) -> Result<(Key, Value), ScenarioError> {
    let (key, value) = assignment
        .split_once('=')
        .ok_or_else(|| ScenarioError::Assignment(brief(assignment)))?;
    let key = Key::named(key.trim())?;
    Ok((key, parse_value(key, value.trim())?))
}

/// Reads `text` as a value of `key`'s type: a number, a whole number, `true`/`false`, a word
/// (quoted or bare), a list (`[1e6, 2e6]` or `1e6, 2e6`), text (quoted or bare); `unset` for
/// an optional key. The range is checked when the value is set.
///
/// # Errors
/// [`ScenarioError::WrongType`] naming the key, the text and what it accepts.
pub fn parse_value(key: Key, text: &str) -> Result<Value, ScenarioError> {
    let wrong = || ScenarioError::WrongType {
        key: key.name().to_string(),
        value: brief(text),
        expected: key.expected(),
    };
    if key.optional() && text == "unset" {
        return Ok(Value::Unset);
    }
    let number = |t: &str| t.trim().parse::<f64>().ok();
    match key.shape() {
        Shape::Real => number(text).map(Value::Real).ok_or_else(wrong),
        Shape::Integer => text.parse::<i64>().map(Value::Integer).map_err(|_| wrong()),
        Shape::Bool => match text {
            "true" => Ok(Value::Bool(true)),
            "false" => Ok(Value::Bool(false)),
            _ => Err(wrong()),
        },
        Shape::Choice(words, _) => {
            let word = unquote(text);
            words
                .iter()
                .find(|w| **w == word)
                .map(|w| Value::Word(w))
                .ok_or_else(wrong)
        }
        Shape::List => {
            let inner = text
                .strip_prefix('[')
                .and_then(|t| t.strip_suffix(']'))
                .unwrap_or(text);
            if inner.trim().is_empty() {
                return Ok(Value::List(Vec::new()));
            }
            let items: Option<Vec<f64>> = inner.split(',').map(number).collect();
            items.map(Value::List).ok_or_else(wrong)
        }
        Shape::Text | Shape::Name { .. } => Ok(Value::Text(unquote(text).to_string())),
    }
}

/// `text` without one pair of surrounding double quotes.
fn unquote(text: &str) -> &str {
    text.strip_prefix('"')
        .and_then(|t| t.strip_suffix('"'))
        .unwrap_or(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(name: &str) -> Key {
        Key::named(name).expect("a key")
    }

    #[test]
    fn values_are_read_as_their_keys_type() {
        assert_eq!(parse_value(key("backlash"), "5e-5"), Ok(Value::Real(5e-5)));
        assert_eq!(parse_value(key("teeth_1p"), "17"), Ok(Value::Integer(17)));
        assert_eq!(parse_value(key("coupled"), "false"), Ok(Value::Bool(false)));
        assert_eq!(
            parse_value(key("supports"), "\"rigid\""),
            Ok(Value::Word("rigid"))
        );
        assert_eq!(
            parse_value(key("supports"), "rigid"),
            Ok(Value::Word("rigid"))
        );
        assert_eq!(
            parse_value(key("stiffness_harmonics"), "[1e6, 2e6]"),
            Ok(Value::List(vec![1e6, 2e6]))
        );
        assert_eq!(parse_value(key("alpha"), "unset"), Ok(Value::Unset));
        assert!(parse_value(key("teeth_1p"), "17.5").is_err());
        assert!(parse_value(key("supports"), "wobbly").is_err());
    }

    #[test]
    fn long_or_multiline_text_is_quoted_briefly_on_one_line() {
        let quoted = brief(&format!("a\nb{}", "x".repeat(200)));
        assert!(!quoted.contains('\n'));
        assert!(quoted.chars().count() <= QUOTE_LIMIT + 1);
    }
}
