//! The HTML the report page is written in: escaped text, numbers checked finite before they
//! are written, and tables. Knows nothing of flights.

use super::ReportError;

/// `text` with the five characters that mean something in HTML (in text and in quoted
/// attribute values) replaced by their references.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// `x` with `decimals` decimals, or the [`ReportError::NonFinite`] that names `field`.
pub fn number(x: f64, decimals: usize, field: &str) -> Result<String, ReportError> {
    if x.is_finite() {
        Ok(format!("{x:.decimals$}"))
    } else {
        Err(ReportError::NonFinite {
            field: field.to_string(),
        })
    }
}

/// `x` (`None`: an em dash) with `decimals` decimals.
pub fn optional(x: Option<f64>, decimals: usize, field: &str) -> Result<String, ReportError> {
    x.map_or(Ok("\u{2014}".to_string()), |x| number(x, decimals, field))
}

/// A table being written: a caption, a header row, then rows of cells already in HTML.
pub struct Table {
    html: String,
}

impl Table {
    /// A table of class `class` captioned `caption` (text) with the column heads `heads`
    /// (text; none: a table of rows only, each a name and its value).
    pub fn new(class: &str, caption: &str, heads: &[&str]) -> Table {
        let mut html = format!(
            "<table class=\"{}\">\n<caption>{}</caption>\n",
            escape(class),
            escape(caption)
        );
        if !heads.is_empty() {
            html += "<thead><tr>";
            for h in heads {
                html += &format!("<th scope=\"col\">{}</th>", escape(h));
            }
            html += "</tr></thead>\n";
        }
        html += "<tbody>\n";
        Table { html }
    }

    /// A row: its first cell is the row's head (text), the others are HTML.
    pub fn row(&mut self, head: &str, cells: &[String]) {
        self.row_classed("", head, cells);
    }

    /// [`Table::row`] with a class on the row (`""`: none).
    pub fn row_classed(&mut self, class: &str, head: &str, cells: &[String]) {
        if class.is_empty() {
            self.html += "<tr>";
        } else {
            self.html += &format!("<tr class=\"{}\">", escape(class));
        }
        self.html += &format!("<th scope=\"row\">{}</th>", escape(head));
        for c in cells {
            self.html += &format!("<td>{c}</td>");
        }
        self.html += "</tr>\n";
    }

    /// The finished table.
    pub fn finish(self) -> String {
        self.html + "</tbody>\n</table>\n"
    }
}

/// A verdict word in a badge: `ok` green, otherwise red.
pub fn badge(ok: bool, yes: &str, no: &str) -> String {
    let (class, word) = if ok { ("ok", yes) } else { ("bad", no) };
    format!("<span class=\"badge {class}\">{}</span>", escape(word))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_what_html_reads_as_markup() {
        assert_eq!(
            escape(r#"<b a="1" b='2'>&amp;</b>"#),
            "&lt;b a=&quot;1&quot; b=&#39;2&#39;&gt;&amp;amp;&lt;/b&gt;"
        );
        assert_eq!(escape("pier P1 \u{e9}st"), "pier P1 \u{e9}st");
    }

    #[test]
    fn numbers_are_checked_finite() {
        assert_eq!(number(1.234_56, 2, "x").expect("finite"), "1.23");
        assert_eq!(optional(None, 2, "x").expect("none"), "\u{2014}");
        let e = number(f64::NAN, 2, "tours[0].flown_s").expect_err("NaN");
        assert!(
            matches!(e, ReportError::NonFinite { ref field } if field == "tours[0].flown_s"),
            "{e:?}"
        );
        assert!(optional(Some(f64::INFINITY), 1, "x").is_err());
    }

    #[test]
    fn tables_escape_their_heads() {
        let mut t = Table::new("points", "Tour <1>", &["point", "time (s)"]);
        t.row("a&b", &["<i>1</i>".into()]);
        let html = t.finish();
        assert!(html.contains("<caption>Tour &lt;1&gt;</caption>"));
        assert!(html.contains("<th scope=\"row\">a&amp;b</th><td><i>1</i></td>"));
        assert!(html.ends_with("</table>\n"));
    }
}
