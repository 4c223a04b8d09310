//! One atom in its canonical spelling: numbers, units and names exactly as written (so that no
//! value can change), single spaces between the parts of a value, `, ` between components.

use crate::syntax::ast::{Atom, Number, Quantity, RangeEnd, UnitExpr, Vector};

/// `atom` as the formatter writes it; `source` is the text the atom was parsed from.
pub fn atom(source: &str, atom: &Atom) -> String {
    match atom {
        Atom::Quantity(q) => quantity(source, q),
        Atom::Vector(v) => vector(source, v),
        Atom::Range(r) => format!("{} .. {}", end(source, &r.low), end(source, &r.high)),
        Atom::Str(s) => slice(source, s.span).to_string(),
        Atom::Word(w) => w.as_str().to_string(),
        Atom::Call(c) => format!("{}({})", c.name.as_str(), numbers(source, &c.args)),
    }
}

fn end(source: &str, end: &RangeEnd) -> String {
    match end {
        RangeEnd::Quantity(q) => quantity(source, q),
        RangeEnd::Vector(v) => vector(source, v),
    }
}

fn quantity(source: &str, q: &Quantity) -> String {
    with_unit(slice(source, q.number.span).to_string(), q.unit.as_ref())
}

fn vector(source: &str, v: &Vector) -> String {
    with_unit(
        format!("({})", numbers(source, &v.components)),
        v.unit.as_ref(),
    )
}

fn with_unit(mut value: String, unit: Option<&UnitExpr>) -> String {
    if let Some(u) = unit {
        value.push(' ');
        value.push_str(&u.text);
    }
    value
}

fn numbers(source: &str, numbers: &[Number]) -> String {
    numbers
        .iter()
        .map(|n| slice(source, n.span))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The text of a span of the parsed source (always in bounds for spans the parser made).
fn slice(source: &str, span: crate::span::Span) -> &str {
    source.get(span.start..span.end).unwrap_or("")
}
