//! Reading typed values out of syntax atoms: quantities converted to SI, vectors, ranges,
//! integers, choices and `diag(...)`. Each reader reports what is wrong and returns `None`.

use super::error::CheckError;
use super::Sink;
use crate::ir::Interval;
use crate::span::Span;
use crate::syntax::ast::{Atom, Number, Quantity, RangeEnd, UnitExpr, Vector, Word};
use crate::units::{self, Dim, UnitError};
use nalgebra::Vector3;

/// What an atom is, in words, for "expected X, found Y".
pub fn describe(atom: &Atom) -> &'static str {
    match atom {
        Atom::Quantity(q) if q.unit.is_some() => "a quantity",
        Atom::Quantity(_) => "a number",
        Atom::Vector(_) => "a vector",
        Atom::Range(_) => "a range",
        Atom::Str(_) => "a name",
        Atom::Word(_) => "a word",
        Atom::Call(_) => "a `diag(...)` matrix",
    }
}

/// A unit a user would write for a dimension, for help texts.
pub fn example_unit(dim: Dim) -> &'static str {
    match dim {
        d if d == Dim::LENGTH => "m",
        d if d == Dim::TIME => "s",
        d if d == Dim::MASS => "kg",
        d if d == Dim::ANGLE => "deg",
        d if d == Dim::SPEED => "m/s",
        d if d == Dim::ACCEL => "m/s^2",
        d if d == Dim::ANGULAR_RATE => "deg/s",
        d if d == Dim::FORCE => "N",
        d if d == Dim::FORCE_RATE => "N/s",
        d if d == Dim::VOLUME => "m^3",
        d if d == Dim::INERTIA => "kg*m^2",
        _ => "SI units",
    }
}

/// Formats an SI value for messages: up to 6 significant digits, no trailing zeros.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor();
    if !(-4.0..6.0).contains(&magnitude) {
        return format!("{x:.4e}");
    }
    let decimals = (5.0 - magnitude).clamp(0.0, 10.0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Reads exactly one atom after a field; reports a missing or extra value.
pub fn single<'a>(
    sink: &mut Sink,
    field: &Word,
    item: &str,
    atoms: &'a [Atom],
    expected: &str,
) -> Option<&'a Atom> {
    let Some(first) = atoms.first() else {
        sink.push(CheckError::MissingValue {
            field: field.text.to_string(),
            span: field.span,
            expected: expected.to_string(),
            help: format!("write `{} <value>`, the value being {expected}", field.text),
        });
        return None;
    };
    if let Some(extra) = atoms.get(1) {
        let last = atoms.last().map_or(extra.span(), Atom::span);
        let _ = item;
        sink.push(CheckError::UnexpectedArgument {
            item: field.text.to_string(),
            found: describe(extra).to_string(),
            span: extra.span().join(last),
            help: match extra {
                Atom::Word(w) => format!(
                    "`{}` takes one value; put `{}` on its own line if it is another field",
                    field.text, w.text
                ),
                _ => format!("`{}` takes one value", field.text),
            },
        });
    }
    Some(first)
}

fn finite(sink: &mut Sink, n: &Number, source_text: impl Fn(Span) -> String) -> Option<f64> {
    if n.value.is_finite() {
        Some(n.value)
    } else {
        sink.push(CheckError::NumberNotFinite {
            text: source_text(n.span),
            span: n.span,
        });
        None
    }
}

/// The SI factor of `unit` for a value of dimension `dim`, or a diagnostic.
fn unit_factor(
    sink: &mut Sink,
    field: &str,
    unit: Option<&UnitExpr>,
    dim: Dim,
    value_span: Span,
) -> Option<f64> {
    let Some(unit) = unit else {
        if dim == Dim::NONE {
            return Some(1.0);
        }
        sink.push(CheckError::MissingUnit {
            field: field.to_string(),
            expected: dim.noun(),
            span: value_span,
            help: format!("add a unit, e.g. `{}`", example_unit(dim)),
        });
        return None;
    };
    if dim == Dim::NONE {
        sink.push(CheckError::UnexpectedUnit {
            field: field.to_string(),
            span: unit.span,
            help: format!("write the number alone: `{field} <number>`"),
        });
        return None;
    }
    let factors = unit.factors().map(|f| (f.name, f.power));
    match units::resolve(factors) {
        Ok(u) if u.dim == dim => Some(u.to_si),
        Ok(u) => {
            sink.push(CheckError::UnitMismatch {
                field: field.to_string(),
                expected: dim.noun(),
                found: u.dim.noun(),
                span: unit.span,
                help: format!(
                    "`{field}` is {}: write it e.g. in `{}`",
                    dim.noun(),
                    example_unit(dim)
                ),
            });
            None
        }
        Err(UnitError::Unknown {
            index,
            name,
            suggestion,
        }) => {
            let span = unit.factors().nth(index).map_or(unit.span, |f| f.span);
            let known: Vec<&str> = units::unit_names().collect();
            sink.push(CheckError::UnknownUnit {
                unit: name,
                span,
                help: match suggestion {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => format!("known units: {}", known.join(", ")),
                },
            });
            None
        }
        Err(UnitError::ExponentTooLarge { index }) => {
            let span = unit.factors().nth(index).map_or(unit.span, |f| f.span);
            sink.push(CheckError::UnitExponent {
                unit: unit
                    .factors()
                    .nth(index)
                    .map_or(String::new(), |f| f.name.to_string()),
                span,
            });
            None
        }
    }
}

/// The checker's context for reading values: the diagnostics sink and the source text (for
/// quoting numbers as written).
pub struct Reader<'s> {
    pub sink: Sink,
    pub source: &'s str,
}

/// Whether a value must be positive or may also be zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sign {
    Positive,
    NonNegative,
}

impl Reader<'_> {
    /// `x` if it has the required sign, else an `out_of_domain` diagnostic on `atom`.
    pub fn check_sign(&mut self, field: &str, atom: &Atom, x: f64, sign: Sign) -> Option<f64> {
        let (ok, requirement, help) = match sign {
            Sign::Positive => (
                x > 0.0,
                "positive",
                format!("`{field}` must be greater than zero"),
            ),
            Sign::NonNegative => (
                x >= 0.0,
                "zero or more",
                format!("`{field}` cannot be negative"),
            ),
        };
        self.within(field, atom, x, ok, requirement, help)
    }

    /// `x` if `ok`, else an `out_of_domain` diagnostic on `atom` saying what `field` requires.
    pub fn within(
        &mut self,
        field: &str,
        atom: &Atom,
        x: f64,
        ok: bool,
        requirement: &str,
        help: String,
    ) -> Option<f64> {
        if ok {
            return Some(x);
        }
        self.sink.push(CheckError::OutOfDomain {
            field: field.to_string(),
            requirement: requirement.to_string(),
            value: self.text(atom.span()),
            span: atom.span(),
            help,
        });
        None
    }

    /// A scalar of dimension `dim` (SI) with the required sign.
    pub fn signed(&mut self, field: &str, atom: &Atom, dim: Dim, sign: Sign) -> Option<f64> {
        let x = self.scalar(field, atom, dim)?;
        self.check_sign(field, atom, x, sign)
    }

    pub fn text(&self, span: Span) -> String {
        self.source
            .get(span.start..span.end)
            .unwrap_or("")
            .to_string()
    }

    fn num(&mut self, n: &Number) -> Option<f64> {
        let source = self.source;
        finite(&mut self.sink, n, |s| {
            source.get(s.start..s.end).unwrap_or("").to_string()
        })
    }

    fn wrong(&mut self, field: &str, expected: &str, atom: &Atom, example: &str) {
        self.sink.push(CheckError::WrongValue {
            field: field.to_string(),
            expected: expected.to_string(),
            found: describe(atom).to_string(),
            span: atom.span(),
            help: format!("for example `{field} {example}`"),
        });
    }

    /// A scalar quantity of dimension `dim`, in SI.
    pub fn quantity_value(&mut self, field: &str, q: &Quantity, dim: Dim) -> Option<f64> {
        let value = self.num(&q.number);
        let factor = unit_factor(&mut self.sink, field, q.unit.as_ref(), dim, q.span);
        self.finite_si(value? * factor?, q.span)
    }

    /// A value that overflows only once converted to SI (`1e307 h`) is reported like a
    /// literal overflow.
    fn finite_si(&mut self, si: f64, span: Span) -> Option<f64> {
        if si.is_finite() {
            return Some(si);
        }
        self.sink.push(CheckError::NumberNotFinite {
            text: self.text(span),
            span,
        });
        None
    }

    /// A scalar of dimension `dim` (SI), from one atom.
    pub fn scalar(&mut self, field: &str, atom: &Atom, dim: Dim) -> Option<f64> {
        match atom {
            Atom::Quantity(q) => self.quantity_value(field, q, dim),
            other => {
                let example = format!("3 {}", example_unit(dim));
                let example = if dim == Dim::NONE { "3" } else { &example };
                self.wrong(field, "a single quantity", other, example);
                None
            }
        }
    }

    /// A vector of `len` components, dimension `dim` (SI).
    pub fn vector(&mut self, field: &str, atom: &Atom, dim: Dim, len: usize) -> Option<Vec<f64>> {
        match atom {
            Atom::Vector(v) => self.vector_value(field, v, dim, len),
            other => {
                let zeros = vec!["0"; len].join(", ");
                self.wrong(
                    field,
                    "a vector",
                    other,
                    &format!("({zeros}) {}", example_unit(dim)),
                );
                None
            }
        }
    }

    pub fn vector_value(
        &mut self,
        field: &str,
        v: &Vector,
        dim: Dim,
        len: usize,
    ) -> Option<Vec<f64>> {
        if v.components.len() != len {
            self.sink.push(CheckError::VectorLength {
                field: field.to_string(),
                expected: len,
                found: v.components.len(),
                span: v.span,
                help: match len {
                    2 => "give (x, y)".to_string(),
                    3 => "give (x, y, z) in the local east-north-up frame".to_string(),
                    n => format!("give {n} components"),
                },
            });
            return None;
        }
        let values: Vec<Option<f64>> = v.components.iter().map(|n| self.num(n)).collect();
        let factor = unit_factor(&mut self.sink, field, v.unit.as_ref(), dim, v.span)?;
        let si: Option<Vec<f64>> = values.into_iter().map(|x| x.map(|x| x * factor)).collect();
        let si = si?;
        if si.iter().all(|x| x.is_finite()) {
            Some(si)
        } else {
            self.finite_si(f64::INFINITY, v.span).map(|_| si)
        }
    }

    pub fn vector3(&mut self, field: &str, atom: &Atom, dim: Dim) -> Option<Vector3<f64>> {
        self.vector(field, atom, dim, 3)
            .map(|v| Vector3::new(v[0], v[1], v[2]))
    }

    /// Both ends of a scalar range, in SI, in the order written (no order check).
    pub fn raw_range(&mut self, field: &str, atom: &Atom, dim: Dim) -> Option<(f64, f64)> {
        let unit = example_unit(dim);
        let Atom::Range(r) = atom else {
            self.wrong(
                field,
                "a range `low .. high`",
                atom,
                &format!("1 {unit} .. 2 {unit}"),
            );
            return None;
        };
        let mut end = |e: &RangeEnd| match e {
            RangeEnd::Quantity(q) => self.quantity_value(field, q, dim),
            RangeEnd::Vector(v) => {
                self.sink.push(CheckError::WrongValue {
                    field: field.to_string(),
                    expected: "a range of single quantities".to_string(),
                    found: "a range of vectors".to_string(),
                    span: v.span,
                    help: format!("for example `{field} 1 {unit} .. 2 {unit}`"),
                });
                None
            }
        };
        let low = end(&r.low);
        let high = end(&r.high);
        Some((low?, high?))
    }

    /// An interval `low < high`, in SI. Equal ends are equal as written (same conversion).
    #[allow(clippy::float_cmp)]
    pub fn interval(&mut self, field: &str, atom: &Atom, dim: Dim) -> Option<Interval> {
        let (low, high) = self.raw_range(field, atom, dim)?;
        let span = atom.span();
        if low < high {
            return Some(Interval {
                min: low,
                max: high,
            });
        }
        let text = |e: &RangeEnd| self.text(e.span());
        let Atom::Range(r) = atom else { return None };
        if low == high {
            self.sink.push(CheckError::EmptyRange {
                field: field.to_string(),
                value: text(&r.low),
                span,
                help: "a range needs a low end strictly below its high end".to_string(),
            });
        } else {
            self.sink.push(CheckError::InvertedRange {
                field: field.to_string(),
                low: text(&r.low),
                high: text(&r.high),
                span,
            });
        }
        None
    }

    /// Both corners of a box `(x, y, z) m .. (x, y, z) m`, in SI, as written.
    pub fn box_corners(
        &mut self,
        field: &str,
        atom: &Atom,
    ) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let Atom::Range(r) = atom else {
            self.wrong(
                field,
                "a box `(x, y, z) m .. (x, y, z) m`",
                atom,
                "(0, 0, 0) m .. (1, 1, 1) m",
            );
            return None;
        };
        let mut corner = |e: &RangeEnd| match e {
            RangeEnd::Vector(v) => self
                .vector_value(field, v, Dim::LENGTH, 3)
                .map(|v| Vector3::new(v[0], v[1], v[2])),
            RangeEnd::Quantity(q) => {
                self.sink.push(CheckError::WrongValue {
                    field: field.to_string(),
                    expected: "a corner `(x, y, z) m`".to_string(),
                    found: "a single quantity".to_string(),
                    span: q.span,
                    help: "a box is given by two opposite corners: `(0, 0, 0) m .. (1, 1, 1) m`"
                        .to_string(),
                });
                None
            }
        };
        let low = corner(&r.low);
        let high = corner(&r.high);
        Some((low?, high?))
    }

    /// A whole number in `[min, max]`, without unit.
    pub fn integer(&mut self, field: &str, atom: &Atom, min: f64, max: f64) -> Option<f64> {
        let value = self.scalar(field, atom, Dim::NONE)?;
        if value.fract() != 0.0 || value < min || value > max {
            self.sink.push(CheckError::NotAnInteger {
                field: field.to_string(),
                value: self.text(atom.span()),
                min: format!("{min:.0}"),
                max: format!("{max:.0}"),
                span: atom.span(),
                help: format!("use a whole number from {min:.0} to {max:.0}"),
            });
            return None;
        }
        Some(value)
    }

    /// One of `options`, given as a bare word.
    pub fn choice<'o>(&mut self, what: &str, atom: &Atom, options: &[&'o str]) -> Option<&'o str> {
        let list = options
            .iter()
            .map(|o| format!("`{o}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let found = match atom {
            Atom::Word(w) => w.text.to_string(),
            other => self.text(other.span()),
        };
        if let Atom::Word(w) = atom {
            if let Some(o) = options.iter().find(|o| **o == w.text) {
                return Some(o);
            }
        }
        let help = match (
            crate::suggest::closest(&found, options.iter().copied()),
            options,
        ) {
            (Some(s), _) => format!("did you mean `{s}`?"),
            (None, [only]) => format!("the only {what} is `{only}`"),
            (None, _) => format!("write one of {list}"),
        };
        self.sink.push(CheckError::UnknownChoice {
            what: what.to_string(),
            found,
            span: atom.span(),
            options: list,
            help,
        });
        None
    }

    /// `diag(a, b, ...)` with `len` entries, each a plain number.
    pub fn diag(&mut self, field: &str, atom: &Atom, len: usize) -> Option<Vec<f64>> {
        let Atom::Call(call) = atom else {
            let ones = vec!["1"; len].join(", ");
            self.wrong(
                field,
                "a diagonal matrix `diag(...)`",
                atom,
                &format!("diag({ones})"),
            );
            return None;
        };
        if call.args.len() != len {
            self.sink.push(CheckError::VectorLength {
                field: field.to_string(),
                expected: len,
                found: call.args.len(),
                span: call.span,
                help: format!("`{field}` is {len}x{len} here: give {len} diagonal entries"),
            });
            return None;
        }
        call.args.iter().map(|n| self.num(n)).collect()
    }
}
