//! Dotted TOML path of a parse error (SPEC §9: messages name the field).
//!
//! The TOML parser reports unknown keys, missing fields and wrong types with a byte span but only
//! the bare key name. This module recovers the full path in the style of the validation messages
//! (`concrete.colour`, `reinforcement[1].bars`, `packing.aggregate[0]`) by reading the table
//! headers that precede the span. It understands the plain layout of scenario files (one key per
//! line, `[table]` and `[[array]]` headers); for anything else it returns `None` and the parser's
//! own message stands alone.

use std::collections::HashMap;

/// The dotted path of the key (or table) on the line that holds byte `offset` of `text`.
pub fn dotted_path_at(text: &str, offset: usize) -> Option<String> {
    let mut table = String::new();
    let mut array_counts: HashMap<String, usize> = HashMap::new();
    let mut start = 0;
    for line in text.split_inclusive('\n') {
        let end = start + line.len();
        let trimmed = strip_comment(line).trim();
        let header = parse_header(trimmed);
        if let Some((name, is_array)) = &header {
            table = if *is_array {
                let n = array_counts.entry(name.clone()).or_insert(0);
                *n += 1;
                format!("{name}[{}]", *n - 1)
            } else {
                name.clone()
            };
        }
        if offset < end {
            if header.is_some() {
                return (!table.is_empty()).then_some(table);
            }
            let key = trimmed.split_once('=')?.0.trim();
            let key = key.trim_matches('"').trim_matches('\'');
            if key.is_empty() {
                return None;
            }
            return Some(if table.is_empty() {
                key.to_string()
            } else {
                format!("{table}.{key}")
            });
        }
        start = end;
    }
    None
}

/// `[name]` → (`name`, false); `[[name]]` → (`name`, true). Whitespace inside brackets ignored.
fn parse_header(line: &str) -> Option<(String, bool)> {
    if let Some(inner) = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]")) {
        return Some((normalise(inner), true));
    }
    let inner = line.strip_prefix('[')?.strip_suffix(']')?;
    Some((normalise(inner), false))
}

fn normalise(name: &str) -> String {
    name.split('.')
        .map(|part| part.trim().trim_matches('"').trim_matches('\''))
        .collect::<Vec<_>>()
        .join(".")
}

/// The line without a trailing `# comment` (a `#` inside a quoted string is kept).
fn strip_comment(line: &str) -> &str {
    let mut in_basic = false;
    let mut in_literal = false;
    let mut escaped = false;
    for (i, ch) in line.char_indices() {
        match ch {
            '\\' if in_basic && !escaped => {
                escaped = true;
                continue;
            }
            '"' if !in_literal && !escaped => in_basic = !in_basic,
            '\'' if !in_basic => in_literal = !in_literal,
            '#' if !in_basic && !in_literal => return &line[..i],
            _ => {}
        }
        escaped = false;
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"x\"\ncolour = 1 # c\n[concrete]\ne_gpa = 2\n\
        [[reinforcement]]\nbars = 1\n[[reinforcement]]\nbars = 2.5\n[[packing.aggregate]]\n";

    fn at(needle: &str) -> Option<String> {
        let offset = TEXT.find(needle).expect("needle in text");
        dotted_path_at(TEXT, offset)
    }

    #[test]
    fn paths() {
        assert_eq!(at("colour").as_deref(), Some("colour"));
        assert_eq!(at("e_gpa").as_deref(), Some("concrete.e_gpa"));
        assert_eq!(at("2.5").as_deref(), Some("reinforcement[1].bars"));
        assert_eq!(at("[[packing").as_deref(), Some("packing.aggregate[0]"));
        assert_eq!(dotted_path_at(TEXT, 10_000), None);
    }

    #[test]
    fn comments_and_quotes() {
        assert_eq!(strip_comment("a = \"#x\" # y"), "a = \"#x\" ");
        assert_eq!(
            parse_header("[ \"packing\" . aggregate ]"),
            Some(("packing.aggregate".into(), false))
        );
    }
}
