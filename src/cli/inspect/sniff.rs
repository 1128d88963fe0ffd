//! The syntax of a file from its first significant line, its name only where the content
//! cannot tell (an empty file, or a `.json` name).

use std::path::Path;

/// The syntax a file is read with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Syntax {
    /// A JSON object.
    Json,
    /// A TOML document.
    Toml,
    /// A CSV table with a header.
    Csv,
}

/// The file name's extension, lower case.
fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

/// The first line that is neither blank nor a `#` comment (both CSV and TOML skip those).
fn first_line(text: &str) -> Option<&str> {
    text.lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
}

/// Whether `line` starts like a TOML key-value pair: a bare or quoted key, then `=`.
fn is_key_value(line: &str) -> bool {
    let key_end = line.find('=').unwrap_or(0);
    let key = line[..key_end].trim();
    !key.is_empty()
        && !key.contains(',')
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.\"' ".contains(c))
}

/// The syntax of `text`, read from `path`: a `{` opens JSON; a `[table]` or `key = value`
/// line is TOML; any other first line is a CSV header. `None` for a file without data
/// whose name does not say either.
pub(super) fn syntax(text: &str, path: &Path) -> Option<Syntax> {
    let ext = extension(path);
    if ext == "json" {
        return Some(Syntax::Json);
    }
    match first_line(text) {
        Some(l) if l.starts_with('{') => Some(Syntax::Json),
        Some(l) if l.starts_with('[') || is_key_value(l) => Some(Syntax::Toml),
        Some(_) => Some(Syntax::Csv),
        None => match ext.as_str() {
            "toml" => Some(Syntax::Toml),
            "csv" => Some(Syntax::Csv),
            _ => None,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn content_decides_over_the_name() {
        let p = Path::new("x.txt");
        assert_eq!(syntax("  {\"format\": 1}", p), Some(Syntax::Json));
        assert_eq!(syntax("# c\n[[obstacle]]\n", p), Some(Syntax::Toml));
        assert_eq!(syntax("name = \"a\"\n", p), Some(Syntax::Toml));
        assert_eq!(syntax("t,x,y\n0,1,2\n", p), Some(Syntax::Csv));
        assert_eq!(
            syntax("demo,i,w\n1,0,1\n", Path::new("w.toml")),
            Some(Syntax::Csv)
        );
        assert_eq!(syntax("", Path::new("room.toml")), Some(Syntax::Toml));
        assert_eq!(syntax("\n", p), None);
    }
}
