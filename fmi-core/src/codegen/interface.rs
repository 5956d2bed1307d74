//! The rows of an FMU's interface document (Markdown) from its variable table: every variable
//! the hand-written part of the document does not name yet, with its causality, variability,
//! unit, start value and meaning, so that a variable added to the table reaches the document by
//! the one refresh of the reviewed copies.

use super::xml::{causality_text, variability_text};
use crate::description::{ModelDescription, Value, Variable};

/// A table with one row per variable of `md` that `named` (the document's hand-written text)
/// does not name as `` `name` ``, in the table's order:
/// `` | `name` | causality | variability | unit | start | meaning | ``.
pub fn table(md: &ModelDescription, named: &str) -> String {
    let header =
        "| name | causality | variability | unit | start | meaning |\n|---|---|---|---|---|---|\n";
    let rows = md
        .variables
        .iter()
        .filter(|v| !named.contains(&format!("`{}`", v.name)))
        .map(|v| {
            format!(
                "| `{}` | {} | {} | {} | {} | {} |\n",
                v.name,
                causality_text(v.causality),
                variability_text(v.variability),
                v.unit.unwrap_or("–"),
                start_text(v),
                v.described(true).replace('|', "\\|"),
            )
        })
        .collect::<String>();
    format!("{header}{rows}")
}

/// The rows of the document's own tables (lines that begin with `|`), outside the blocks
/// generated between a line that begins with `begin` and the next that begins with `end`: what
/// [`table`] must not list again.
pub fn hand_written_rows(document: &str, begin: &str, end: &str) -> String {
    let mut generated = false;
    let mut rows = String::new();
    for line in document.lines() {
        if line.starts_with(begin) {
            generated = true;
        } else if line.starts_with(end) {
            generated = false;
        } else if !generated && line.starts_with('|') {
            rows.push_str(line);
            rows.push('\n');
        }
    }
    rows
}

/// The start value as the document shows it; "(calculated)" where the model computes it.
fn start_text(v: &Variable) -> String {
    match v.start {
        None => "(calculated)".into(),
        Some(Value::Real(x)) => number_text(x),
        Some(Value::Integer(i)) => i.to_string(),
        Some(Value::Boolean(b)) => b.to_string(),
    }
}

/// The shorter of the decimal and the exponent form that read back as `x` (the decimal one on
/// a tie): 2e7, 0.7, -95000, 1.6666666666666666e-4.
fn number_text(x: f64) -> String {
    let (decimal, exponent) = (format!("{x}"), format!("{x:e}"));
    if exponent.len() < decimal.len() {
        exponent
    } else {
        decimal
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture::{EVERY_KIND, table_of};

    #[test]
    fn every_variable_the_text_does_not_name_is_a_row() {
        let md = table_of(EVERY_KIND);
        let table = table(&md, "the input `x` and the output `y` (and `k2` mentioned)");
        let lines: Vec<&str> = table.lines().skip(2).collect();
        assert_eq!(
            lines,
            [
                "| `k` | parameter | tunable | – | 2 | a gain |",
                "| `mode` | parameter | fixed | – | 1 | a mode |",
                "| `n` | parameter | fixed | – | 3 | a count |",
                "| `on` | parameter | fixed | – | true | a switch |",
            ]
        );
    }

    #[test]
    fn the_hand_written_rows_are_those_of_tables_outside_generated_blocks() {
        let document = "`x` in prose\n| `y` | a row |\n<!-- BEGIN a -->\n| `z` | generated |\n<!-- END -->\n| `w` |\n";
        assert_eq!(
            hand_written_rows(document, "<!-- BEGIN", "<!-- END"),
            "| `y` | a row |\n| `w` |\n"
        );
    }

    #[test]
    fn numbers_take_their_shorter_form() {
        let texts: Vec<String> = [2e7, 0.7, -95000.0, 1e-4, 0.01, 2500.0, 10.0 / 60000.0]
            .into_iter()
            .map(number_text)
            .collect();
        assert_eq!(
            texts,
            [
                "2e7",
                "0.7",
                "-95000",
                "1e-4",
                "0.01",
                "2500",
                "1.6666666666666666e-4"
            ]
        );
    }
}
