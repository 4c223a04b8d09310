//! Hover: a field's documentation, and for a value its SI form (the unit table of
//! `crate::units`).

use super::locate::{locate, Target};
use crate::check::docs;
use crate::check::survey::SurveyCount;
use crate::span::Span;
use crate::syntax::ast::{Atom, File, Number, Quantity, RangeEnd, UnitExpr, Vector};
use crate::units::{self, Dim};

/// Markdown to show for the offset, and the span it is about.
#[derive(Debug, Clone, PartialEq)]
pub struct Hover {
    pub markdown: String,
    pub span: Span,
}

/// The hover at byte `offset` of `text`, parsed as `file`; `surveys` are the counts the
/// checker found for its surveys (a survey's head says how many points it makes).
pub fn hover(text: &str, file: &File, offset: usize, surveys: &[SurveyCount]) -> Option<Hover> {
    let found = locate(file, offset)?;
    let stmt = found.statement();
    let head = stmt.head.as_str();
    match found.target {
        Target::Head => {
            let doc = docs::doc(found.parent_head(), head)?;
            let mut markdown = format!("**`{head}`**: {doc}");
            if head == "survey" {
                markdown.push_str("\n\n");
                markdown.push_str(&survey_count(stmt, surveys));
            }
            Some(Hover {
                markdown,
                span: stmt.head.span,
            })
        }
        Target::Atom {
            atom: Atom::Word(w),
            ..
        } => {
            let doc = docs::doc(head, w.as_str())
                .or_else(|| docs::doc(found.parent_head(), w.as_str()))?;
            Some(Hover {
                markdown: format!("**`{}`**: {doc}", w.as_str()),
                span: w.span,
            })
        }
        Target::Atom { atom, key } => {
            // The field a value belongs to: its clause key, or the statement itself.
            let (container, field) = match key {
                Some(k) => (head, k.as_str()),
                None => (found.parent_head(), head),
            };
            let mut lines = vec![format!("**`{field}`**")];
            if let Some(value) = si_value(text, atom) {
                lines.push(value);
            }
            if let Some(doc) = docs::doc(container, field) {
                lines.push(doc.to_string());
            }
            if lines.len() == 1 {
                return None;
            }
            Some(Hover {
                markdown: lines.join("\n\n"),
                span: atom.span(),
            })
        }
    }
}

/// How many points a survey statement makes, as the checker counted them.
fn survey_count(stmt: &crate::syntax::ast::Statement, surveys: &[SurveyCount]) -> String {
    let name = match stmt.atoms.first() {
        Some(Atom::Str(s)) => s.value.as_str(),
        _ => "",
    };
    match surveys.iter().find(|c| c.span == stmt.span) {
        Some(c) if c.points > 0 => {
            let mut line = match c.points {
                1 => format!("Makes **1** inspection point, `{name}/1`."),
                n => format!("Makes **{n}** inspection points, `{name}/1` .. `{name}/{n}`."),
            };
            if c.dropped > 0 {
                line.push_str(&format!(
                    " {} more are left out, too close to other obstacles.",
                    c.dropped
                ));
            }
            line
        }
        Some(c) => format!(
            "Makes no inspection point: all its {} are too close to other obstacles.",
            c.dropped
        ),
        None => "Makes no inspection point until the problems on this line are fixed.".to_string(),
    }
}

/// `` `3 km/h` = 0.8333333333333334 m/s (SI) ``, or why there is no SI value.
fn si_value(text: &str, atom: &Atom) -> Option<String> {
    let written = text.get(atom.span().start..atom.span().end)?;
    let si = match atom {
        Atom::Quantity(q) => quantity(text, q),
        Atom::Vector(v) => vector(text, v),
        Atom::Range(r) => match (end(text, &r.low), end(text, &r.high)) {
            (Ok(low), Ok(high)) => Ok(format!("{low} .. {high}")),
            (Err(e), _) | (_, Err(e)) => Err(e),
        },
        _ => return None,
    };
    Some(match si {
        Ok(si) => format!("`{written}` = {si} (SI)"),
        Err(why) => format!("`{written}`: {why}"),
    })
}

fn end(text: &str, end: &RangeEnd) -> Result<String, String> {
    match end {
        RangeEnd::Quantity(q) => quantity(text, q),
        RangeEnd::Vector(v) => vector(text, v),
    }
}

fn quantity(text: &str, q: &Quantity) -> Result<String, String> {
    let (factor, dim) = unit(text, q.unit.as_ref())?;
    Ok(with_dim(number(q.number, factor)?, dim))
}

fn vector(text: &str, v: &Vector) -> Result<String, String> {
    let (factor, dim) = unit(text, v.unit.as_ref())?;
    let parts = v
        .components
        .iter()
        .map(|n| number(*n, factor))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(with_dim(format!("({})", parts.join(", ")), dim))
}

fn with_dim(value: String, dim: Dim) -> String {
    if dim == Dim::NONE {
        value
    } else {
        format!("{value} {dim}")
    }
}

fn number(n: Number, factor: f64) -> Result<String, String> {
    let si = n.value * factor;
    if si.is_finite() {
        Ok(format!("{si}"))
    } else {
        Err("not a finite number in SI".to_string())
    }
}

/// The SI factor and dimension of a unit (none: a plain number).
fn unit(text: &str, unit: Option<&UnitExpr>) -> Result<(f64, Dim), String> {
    let Some(u) = unit else {
        return Ok((1.0, Dim::NONE));
    };
    match units::resolve(u.factors().map(|f| (f.name, f.power))) {
        Ok(resolved) => Ok((resolved.to_si, resolved.dim)),
        Err(_) => Err(format!(
            "`{}` is not a known unit",
            text.get(u.span.start..u.span.end).unwrap_or("")
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "mission \"m\" {\n  limits {\n    speed 0.2 m/s .. 36 km/h\n  }\n  base \"b\" at (1, 2, 3) km heading 90 deg speed 3 furlong\n}\n";

    fn at(needle: &str) -> Hover {
        let offset = SRC.find(needle).expect("in the text") + 1;
        let file = crate::syntax::parse(SRC).expect("parses");
        hover(SRC, &file, offset, &[]).unwrap_or_else(|| panic!("no hover on {needle}"))
    }

    #[test]
    fn a_range_shows_its_si_ends_and_the_field_doc() {
        let h = at("0.2 m/s");
        assert!(
            h.markdown.contains("= 0.2 m/s .. 10 m/s (SI)"),
            "{}",
            h.markdown
        );
        assert!(h.markdown.contains("Airspeed V range"), "{}", h.markdown);
        assert_eq!(&SRC[h.span.start..h.span.end], "0.2 m/s .. 36 km/h");
    }

    #[test]
    fn a_clause_value_is_documented_by_its_key() {
        let h = at("(1, 2, 3) km");
        assert!(
            h.markdown.contains("= (1000, 2000, 3000) m (SI)"),
            "{}",
            h.markdown
        );
        assert!(h.markdown.contains("**`at`**"), "{}", h.markdown);
        // An angle is converted to radians.
        let h = at("90 deg");
        assert!(
            h.markdown.contains("= 1.5707963267948966 rad (SI)"),
            "{}",
            h.markdown
        );
        let h = at("3 furlong");
        assert!(
            h.markdown.contains("`furlong` is not a known unit"),
            "{}",
            h.markdown
        );
    }

    #[test]
    fn heads_and_keys_show_their_doc() {
        assert!(at("limits").markdown.contains("State and control limits"));
        assert!(at("heading").markdown.contains("normalised"));
        let file = crate::syntax::parse(SRC).expect("parses");
        assert!(hover(SRC, &file, SRC.len(), &[]).is_none());
    }

    #[test]
    fn a_survey_says_how_many_points_it_makes() {
        let src = include_str!("../../missions/bridge-survey.mission");
        let file = crate::syntax::parse(src).expect("parses");
        let checked = crate::check::check(src, &file);
        let offset = src.find("survey \"P1 rings\"").expect("the survey") + 1;
        let h = hover(src, &file, offset, &checked.surveys).expect("a hover");
        let Some(crate::ir::Task::Inspect(points)) = checked.mission.map(|m| m.task) else {
            panic!("an inspection mission")
        };
        let n = points
            .iter()
            .filter(|p| p.name.starts_with("P1 rings/"))
            .count();
        assert!(n > 0);
        assert!(
            h.markdown.contains(&format!(
                "Makes **{n}** inspection points, `P1 rings/1` .. `P1 rings/{n}`"
            )),
            "{}",
            h.markdown
        );
        // Without the checker's counts (a survey with errors), it says so.
        let h = hover(src, &file, offset, &[]).expect("a hover");
        assert!(h.markdown.contains("until the problems"), "{}", h.markdown);
    }
}
