//! `sim::html::page`, the report page of `missionc sim --report`: its structure read back with
//! an XML parser (the page is well-formed XML), what it must not hold (scripts, resources from
//! elsewhere), escaping, finite numbers, and the command line (atomic write, `sim::write`).
//! Chromium opens the page in `.ci/run` (`tests/consumers/report/`).

use missionc::ir::Mission;
use missionc::plan::Plan;
use missionc::sim::flight::{fly, Flight};
use missionc::sim::html::{page, MonteCarlo, ReportError};
use missionc::sim::monte_carlo::monte_carlo;
use missionc::wind::WindField;
use roxmltree::{Document, Node};
use std::process::Command;

const FIVE_POINTS: &str = include_str!("../data/emit/five-points.mission");

fn flown(source: &str) -> (Mission, Plan, Flight) {
    let m = missionc::check_source(source)
        .mission
        .expect("the mission checks");
    let plan = missionc::plan::compile(&m).expect("the mission plans");
    let f = fly(&m, &plan, &WindField::new(&m.wind)).expect("the mission flies");
    (m, plan, f)
}

/// The page read as XML (its `<!DOCTYPE html>` is a DTD to roxmltree).
fn parse(html: &str) -> Document<'_> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    Document::parse_with_options(html, options).expect("the page is well-formed")
}

fn text(n: Node) -> String {
    n.descendants()
        .filter(|d| d.is_text())
        .filter_map(|d| d.text())
        .collect::<String>()
        .trim()
        .to_string()
}

fn all<'a, 'i>(doc: &'a Document<'i>, tag: &str, class: &str) -> Vec<Node<'a, 'i>> {
    doc.descendants()
        .filter(|n| {
            n.has_tag_name(tag) && (class.is_empty() || n.attribute("class") == Some(class))
        })
        .collect()
}

/// The cells of a table's body rows, as text (the row head first).
fn rows(table: Node) -> Vec<Vec<String>> {
    table
        .descendants()
        .filter(|n| n.has_tag_name("tbody"))
        .flat_map(|b| b.children().filter(|r| r.has_tag_name("tr")))
        .map(|r| r.children().filter(|c| c.is_element()).map(text).collect())
        .collect()
}

/// What no report page may hold: a script, a frame or embedded object, an element that loads
/// something (`src`, `href`, `srcset`, CSS `url(` or `@import`), and any URL but the SVG
/// namespace.
fn assert_self_contained(html: &str, doc: &Document) {
    for tag in ["script", "link", "iframe", "object", "embed", "img", "base"] {
        assert!(all(doc, tag, "").is_empty(), "a <{tag}> element");
    }
    assert!(!html.to_ascii_lowercase().contains("<script"));
    for n in doc.descendants().filter(Node::is_element) {
        for a in n.attributes() {
            let name = a.name().to_ascii_lowercase();
            assert!(
                !["src", "href", "srcset", "action", "data"].contains(&name.as_str())
                    && !name.starts_with("on"),
                "<{} {}=...>",
                n.tag_name().name(),
                a.name()
            );
        }
    }
    assert!(!html.contains("url(") && !html.contains("@import"));
    let urls = html.match_indices("://").count();
    let namespaces = html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count();
    assert_eq!(urls, namespaces, "a URL other than the SVG namespace");
}

#[test]
fn the_page_holds_the_summary_the_tours_their_points_and_the_figures() {
    let (m, plan, f) = flown(FIVE_POINTS);
    let html = page(&m, &plan, &f, None).expect("the page");
    let doc = parse(&html);
    assert_self_contained(&html, &doc);
    assert_eq!(
        text(all(&doc, "title", "")[0]),
        "five points: flight report"
    );
    assert_eq!(text(all(&doc, "h1", "")[0]), "five points");
    let ids: Vec<&str> = all(&doc, "section", "")
        .iter()
        .filter_map(|s| s.attribute("id"))
        .collect();
    assert_eq!(ids, ["summary", "tours", "figures"]);

    let summary = rows(all(&doc, "table", "summary")[0]);
    let value = |name: &str| {
        summary
            .iter()
            .find(|r| r[0] == name)
            .unwrap_or_else(|| panic!("no {name} in {summary:?}"))[1]
            .clone()
    };
    let r = &f.report;
    assert_eq!(value("points inspected"), "5 of 5");
    assert_eq!(
        value("position error, max (m)"),
        format!("{:.2}", r.max_position_error_m)
    );
    assert_eq!(value("tours"), "2");

    // A table per tour and one of its points, a row per point in the order flown.
    let tours = all(&doc, "table", "tour");
    let points = all(&doc, "table", "points");
    assert_eq!((tours.len(), points.len()), (r.tours.len(), r.tours.len()));
    for (k, t) in r.tours.iter().enumerate() {
        let figures = &rows(tours[k])[0];
        assert_eq!(figures[0], format!("tour {}", k + 1));
        assert_eq!(figures[3], format!("{:.1}", t.flown_s));
        let got = rows(points[k]);
        assert_eq!(got.len(), t.points.len());
        for (row, p) in got.iter().zip(&t.points) {
            assert_eq!(row[0], p.name);
            assert_eq!(row[1], "inspection");
            assert_eq!(row[2], "reached");
            assert_eq!(row[3], format!("{:.1}", p.at_s));
            let dwell = p.dwell_farthest_m.expect("a dwell");
            assert_eq!(row[5], format!("{dwell:.2}"));
            let heading = p.dwell_heading_error_rad.expect("a hover").to_degrees();
            assert_eq!(row[6], format!("{heading:.1}"));
        }
    }

    // The six figures of `--plot`, inline, in their order.
    let figures = missionc::sim::plot::figures(&m, &plan, &f).expect("figures");
    let inline = all(&doc, "figure", "");
    assert_eq!(inline.len(), figures.len());
    for (fig, node) in figures.iter().zip(&inline) {
        assert!(node.children().any(|c| c.has_tag_name("svg")));
        assert!(html.contains(&fig.svg), "{} inline as drawn", fig.file_name);
    }
    // The same flight, the same bytes.
    assert_eq!(page(&m, &plan, &f, None).expect("again"), html);
}

#[test]
fn names_are_escaped_and_a_failed_point_says_so() {
    let source = FIVE_POINTS
        .replace(
            "\"five points\"",
            r#""<script>alert('x')</script> & \"co\"""#,
        )
        .replace("inspect \"c\"", r#"inspect "c <b>&amp;""#);
    let (m, plan, mut f) = flown(&source);
    assert!(m.name.contains("<script>"), "{}", m.name);
    f.report.tours[0].points[0].outcome = missionc::sim::report::PointOutcome::Missed;
    f.report.success = false;
    let html = page(&m, &plan, &f, None).expect("the page");
    let doc = parse(&html);
    assert_self_contained(&html, &doc);
    assert_eq!(text(all(&doc, "h1", "")[0]), m.name);
    assert!(html
        .contains("<h1>&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;co&quot;</h1>"));
    let first = &rows(all(&doc, "table", "points")[0])[0];
    assert_eq!(
        (first[0].as_str(), first[2].as_str()),
        ("c <b>&amp;", "missed")
    );
    let row = all(&doc, "tr", "bad");
    assert_eq!(row.len(), 1, "the missed point's row is marked");
    assert_eq!(text(all(&doc, "span", "badge bad")[0]), "failed");
}

#[test]
fn monte_carlo_runs_give_the_success_rate_percentiles_and_every_run() {
    let (m, plan, f) = flown(FIVE_POINTS);
    let runs = monte_carlo(&m, &plan, 3, 11).expect("the runs fly");
    let mc = MonteCarlo {
        report: &runs,
        seed: 11,
    };
    let html = page(&m, &plan, &f, Some(mc)).expect("the page");
    let doc = parse(&html);
    assert_self_contained(&html, &doc);
    let ids: Vec<&str> = all(&doc, "section", "")
        .iter()
        .filter_map(|s| s.attribute("id"))
        .collect();
    assert_eq!(ids, ["summary", "monte-carlo", "tours", "figures"]);
    let heading = text(all(&doc, "h2", "")[0]);
    assert_eq!(
        heading,
        format!(
            "Monte Carlo: {:.1} % of 3 runs succeed",
            100.0 * runs.success_rate
        )
    );
    let q = rows(all(&doc, "table", "percentiles")[0]);
    let p = &runs.max_position_error_m;
    let expected: Vec<String> = [p.p50, p.p90, p.p99, p.max]
        .iter()
        .map(|x| format!("{x:.2}"))
        .collect();
    assert_eq!(q[0][0], "max");
    assert_eq!(q[0][1..], expected[..]);
    let every = rows(all(&doc, "table", "runs")[0]);
    assert_eq!(every.len(), 3);
    for (row, o) in every.iter().zip(&runs.outcomes) {
        assert_eq!(row[1], o.seed.to_string());
    }
}

#[test]
fn a_non_finite_number_is_refused_with_the_field_that_holds_it() {
    let (m, plan, mut f) = flown(FIVE_POINTS);
    f.report.tours[1].points[0].distance_m = f64::NAN;
    let e = page(&m, &plan, &f, None).expect_err("NaN is not written");
    assert!(
        matches!(&e, ReportError::NonFinite { field } if field == "tours[1].points[0].distance_m"),
        "{e:?}"
    );
    let render = |e| missionc::diagnostic::render_diagnostic("mission.mission", "", e, false);
    insta::assert_snapshot!("sim__non_finite", render(e));
    // Raised by the command line (the library writes nothing); rendered for its snapshot.
    let write = ReportError::Write {
        path: "out/missing/flight.html".into(),
        reason: "No such file or directory (os error 2)".into(),
    };
    insta::assert_snapshot!("sim__write", render(write));
}

#[test]
fn the_command_line_writes_the_page_atomically_or_says_why_not() {
    let dir = std::env::temp_dir().join(format!("missionc-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_missionc"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("NO_COLOR", "1")
            .output()
            .expect("missionc runs")
    };
    let five = "tests/data/emit/five-points.mission";
    let out = dir.join("flight.html").to_string_lossy().into_owned();
    let done = run(&["sim", five, "--report", &out]);
    assert_eq!(
        done.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let html = std::fs::read_to_string(&out).expect("the page");
    parse(&html);
    assert!(!html.contains("id=\"monte-carlo\""));
    let mc = dir.join("mc.html").to_string_lossy().into_owned();
    let done = run(&["sim", five, "--monte-carlo", "2", "--report", &mc]);
    assert_eq!(
        done.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let html = std::fs::read_to_string(&mc).expect("the page");
    assert!(html.contains("<h2>Monte Carlo: ") && html.contains("of 2 runs succeed"));
    // A folder that is a file: `sim::write`, exit 2, and nothing but what was there.
    std::fs::write(dir.join("blocker"), "").expect("a file");
    let bad = dir
        .join("blocker/flight.html")
        .to_string_lossy()
        .into_owned();
    let failed = run(&["sim", five, "--report", &bad]);
    assert_eq!(failed.status.code(), Some(2));
    let err = String::from_utf8_lossy(&failed.stderr);
    assert!(
        err.contains("sim::write") && err.contains("blocker/flight.html"),
        "{err}"
    );
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("listing")
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["blocker", "flight.html", "mc.html"],
        "no temporary file left"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_self_containment_check_catches_what_it_looks_for() {
    let (m, plan, f) = flown(FIVE_POINTS);
    let html = page(&m, &plan, &f, None).expect("the page");
    let broken = [
        "<script>console.log(1)</script>",
        "<img src=\"pier.png\"/>",
        "<link rel=\"stylesheet\" href=\"https://example.org/a.css\"/>",
        "<p style=\"background: url(pier.png)\">x</p>",
        "<p onclick=\"x()\">x</p>",
        "<p>see https://example.org</p>",
    ];
    for b in broken {
        let bad = html.replacen("<footer>", &format!("{b}<footer>"), 1);
        let caught = std::panic::catch_unwind(|| assert_self_contained(&bad, &parse(&bad)));
        assert!(caught.is_err(), "{b} passed");
    }
}
