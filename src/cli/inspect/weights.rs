//! A weights CSV: `demo,i,t,d,w` of `clamp weights` (demo path, sample, time, clearance,
//! weight) or `demo,i,w` of `clamp run` (demo number, sample, weight). Read row by row:
//! every cell a finite number, every weight in `[0, 1]`, each demo's rows together and in
//! order; summarised per demo.

use clamp::api::{Error, InputKind, Location, Result, Weight};
use clamp::weights::WeightSummary;

use super::csv_line::cells;
use super::numbers::{count, num, percent, span};

/// The header of `clamp weights`.
const WEIGHTS_HEADER: [&str; 5] = ["demo", "i", "t", "d", "w"];
/// The header of `clamp run`'s `weights.csv`.
const RUN_HEADER: [&str; 3] = ["demo", "i", "w"];

/// The rows of one demo.
struct Demo {
    label: String,
    times: Vec<f64>,
    weights: Vec<Weight>,
}

/// Numbered lines that are neither blank nor `#` comments (1-based numbers, as editors
/// show them).
fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
}

/// Whether `text` is a weights table: its header's first cell is `demo`.
pub(super) fn is_weights(text: &str) -> bool {
    lines(text)
        .next()
        .and_then(|(_, l)| cells(l))
        .is_some_and(|c| c.first().is_some_and(|c| c == "demo"))
}

/// A bad cell at `line`, column `column`.
fn cell_error(origin: &str, line: usize, column: &str, kind: InputKind, msg: String) -> Error {
    Error::input(
        origin,
        Location::Cell {
            line,
            column: column.into(),
        },
        kind,
        msg,
    )
}

/// The finite number in `cell` of `column`.
fn number(cell: &str, origin: &str, line: usize, column: &str) -> Result<f64> {
    let x: f64 = cell.parse().map_err(|_| {
        cell_error(
            origin,
            line,
            column,
            InputKind::NotANumber,
            format!("found `{cell}`, expected a number"),
        )
    })?;
    if !x.is_finite() {
        return Err(cell_error(
            origin,
            line,
            column,
            InputKind::NonFinite,
            format!("found `{cell}`, expected a finite number"),
        ));
    }
    Ok(x)
}

/// Check the header line; whether it has the `t` and `d` columns.
fn header(cells: &[String], origin: &str, line: usize) -> Result<bool> {
    if cells == WEIGHTS_HEADER {
        Ok(true)
    } else if cells == RUN_HEADER {
        Ok(false)
    } else {
        Err(Error::input(
            origin,
            Location::Line(line),
            InputKind::MissingHeader,
            format!(
                "found `{}`, expected `{}` (clamp weights) or `{}` (clamp run)",
                cells.join(","),
                WEIGHTS_HEADER.join(","),
                RUN_HEADER.join(",")
            ),
        ))
    }
}

/// One row's numbers: its sample index, its time (NaN without a `t` column) and its
/// weight with the clearance (infinite without a `d` column).
fn values(c: &[String], full: bool, origin: &str, line: usize) -> Result<(usize, f64, Weight)> {
    let i = c[1].parse::<usize>().map_err(|_| {
        cell_error(
            origin,
            line,
            "i",
            InputKind::NotANumber,
            format!("found `{}`, expected a sample index 0, 1, ...", c[1]),
        )
    })?;
    let (t, clearance, weight) = if full {
        (
            number(&c[2], origin, line, "t")?,
            number(&c[3], origin, line, "d")?,
            number(&c[4], origin, line, "w")?,
        )
    } else {
        (f64::NAN, f64::INFINITY, number(&c[2], origin, line, "w")?)
    };
    if !(0.0..=1.0).contains(&weight) {
        return Err(cell_error(
            origin,
            line,
            "w",
            InputKind::InvalidValue,
            format!("found {weight}, expected a weight in [0, 1]"),
        ));
    }
    Ok((i, t, Weight { clearance, weight }))
}

/// The demo a row labelled `label` belongs to: the last one, or a new one when the label
/// is new (a label seen before another demo's rows is an error).
fn demo_of<'d>(
    demos: &'d mut Vec<Demo>,
    label: &str,
    origin: &str,
    line: usize,
) -> Result<&'d mut Demo> {
    if demos.last().is_none_or(|last| last.label != label) {
        if demos.iter().any(|x| x.label == label) {
            return Err(cell_error(
                origin,
                line,
                "demo",
                InputKind::InvalidValue,
                format!(
                    "demo `{label}` again after another demo; expected each demo's rows together"
                ),
            ));
        }
        demos.push(Demo {
            label: label.to_string(),
            times: Vec::new(),
            weights: Vec::new(),
        });
    }
    Ok(demos.last_mut().expect("a demo"))
}

/// Add sample `i` at time `t` (checked when `full`) to `demo`: the next index, a later
/// time.
fn extend(
    demo: &mut Demo,
    (i, t, w): (usize, f64, Weight),
    full: bool,
    origin: &str,
    line: usize,
) -> Result<()> {
    if i != demo.weights.len() {
        return Err(cell_error(
            origin,
            line,
            "i",
            InputKind::InvalidValue,
            format!(
                "found {i}, expected {} (each demo's samples in order from 0)",
                demo.weights.len()
            ),
        ));
    }
    if let Some(&last) = demo.times.last().filter(|&&last| full && t <= last) {
        return Err(cell_error(
            origin,
            line,
            "t",
            InputKind::TimeNotIncreasing,
            format!("found {t} after {last}, expected increasing times"),
        ));
    }
    demo.times.push(t);
    demo.weights.push(w);
    Ok(())
}

/// Add the row of `cells` at `line` to `demos`.
fn add_row(
    demos: &mut Vec<Demo>,
    cells: &[String],
    full: bool,
    origin: &str,
    line: usize,
) -> Result<()> {
    let row = values(cells, full, origin, line)?;
    let demo = demo_of(demos, &cells[0], origin, line)?;
    extend(demo, row, full, origin, line)
}

/// Read the table: whether it has times and clearances, and its demos.
fn read(text: &str, origin: &str) -> Result<(bool, Vec<Demo>)> {
    let mut rows = lines(text);
    let (line, head) = rows.next().expect("is_weights saw a header");
    let split = |line: usize, l: &str| {
        cells(l).ok_or_else(|| {
            Error::input(
                origin,
                Location::Line(line),
                InputKind::Syntax,
                "a quote is not closed",
            )
        })
    };
    let head = split(line, head)?;
    let full = header(&head, origin, line)?;
    let mut demos = Vec::new();
    for (line, l) in rows {
        let c = split(line, l)?;
        if c.len() != head.len() {
            return Err(Error::input(
                origin,
                Location::Line(line),
                InputKind::RaggedRow,
                format!(
                    "found {} cells, expected {} (`{}`)",
                    c.len(),
                    head.len(),
                    head.join(",")
                ),
            ));
        }
        add_row(&mut demos, &c, full, origin, line)?;
    }
    if demos.is_empty() {
        return Err(Error::input(
            origin,
            Location::Whole,
            InputKind::TooFewRows,
            "no rows after the header; expected one row per state of each demo",
        ));
    }
    Ok((full, demos))
}

/// One demo's line: its states, times, weights and clearance.
fn demo_line(demo: &Demo, full: bool) -> String {
    let s = WeightSummary::of(&demo.weights);
    let max = demo.weights.iter().map(|w| w.weight).fold(0.0, f64::max);
    let mut line = format!(
        "{}: {}, w min {} mean {} max {}, {} below 0.5",
        demo.label,
        count(s.count, "state"),
        num(s.min_weight),
        num(s.mean),
        num(max),
        percent(s.below_half)
    );
    if full {
        line.push_str(&format!(
            ", {}, min clearance {} m",
            span(&demo.times),
            num(s.min_clearance)
        ));
    }
    line
}

/// The summary of weights CSV `text` from `origin`.
pub(super) fn describe(text: &str, origin: &str) -> Result<String> {
    let (full, demos) = read(text, origin)?;
    let states: usize = demos.iter().map(|d| d.weights.len()).sum();
    let source = if full {
        "`clamp weights`: demo,i,t,d,w"
    } else {
        "`clamp run`: demo,i,w"
    };
    let mut s = format!(
        "weights ({source}): {}, {}",
        count(demos.len(), "demo"),
        count(states, "state")
    );
    for d in &demos {
        s.push_str(&format!("\n  {}", demo_line(d, full)));
    }
    Ok(s)
}
