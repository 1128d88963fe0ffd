//! One CSV line split into cells, `"..."` quoting (with `""` for a quote) undone, as
//! `clamp weights` writes demo paths that hold a comma or a quote.

/// The cells of `line`, trimmed; `None` when a quote is not closed.
pub(super) fn cells(line: &str) -> Option<Vec<String>> {
    let mut out = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            ('"', true) => quoted = false,
            ('"', false) if cell.trim().is_empty() => {
                cell.clear();
                quoted = true;
            }
            (',', false) => out.push(std::mem::take(&mut cell).trim().to_string()),
            (c, _) => cell.push(c),
        }
    }
    if quoted {
        return None;
    }
    out.push(cell.trim().to_string());
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::cells;

    #[test]
    fn quoted_cells_keep_commas_and_quotes() {
        assert_eq!(cells("a,1, 2").unwrap(), ["a", "1", "2"]);
        assert_eq!(cells("\"a,b.csv\",0").unwrap(), ["a,b.csv", "0"]);
        assert_eq!(cells("\"say \"\"hi\"\"\",1").unwrap(), ["say \"hi\"", "1"]);
        assert!(cells("\"open,1").is_none());
    }
}
