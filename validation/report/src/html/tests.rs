//! HTML tests: balanced tags, escaping, summary first, offline, embedding.

use super::*;
use crate::model::{Section, Verdict};
use crate::sample::sample_report;
use crate::testutil::check_html;

#[test]
fn page_is_balanced_and_offline() {
    let r = sample_report();
    let html = to_html(&r, None);
    let tags = check_html(&html);
    for t in [
        "html", "head", "style", "nav", "main", "section", "table", "svg", "figure",
    ] {
        assert!(tags.iter().any(|x| x == t), "no <{t}>");
    }
    assert!(!html.contains("http://") && !html.contains("https://"));
    assert!(!html.contains("<script") && !html.contains("<link"));
    assert!(!html.contains("@import") && !html.contains("url("));
    // One inline <svg> per chart, namespace attributes stripped.
    assert_eq!(html.matches("<svg ").count(), r.charts().count());
    assert!(!html.contains("xmlns"));
}

#[test]
fn user_text_is_escaped() {
    let mut r = sample_report();
    r.sections.push(
        Section::new("x<y", "Tags <script>alert(1)</script> & more")
            .with_intro("a < b & c > d, `<code> & co`")
            .with_block(Block::KeyValues(vec![("k<".into(), "v&\"".into())])),
    );
    let html = to_html(&r, None);
    check_html(&html);
    assert!(!html.contains("<script>"));
    assert!(html.contains("Tags &lt;script&gt;alert(1)&lt;/script&gt; &amp; more"));
    assert!(html.contains("<p>a &lt; b &amp; c &gt; d, <code>&lt;code&gt; &amp; co</code></p>"));
    assert!(html.contains("<th>k&lt;</th><td>v&amp;&quot;</td>"));
    assert!(html.contains("Sample report &lt;all block kinds&gt;"));
    assert!(html.contains("order of convergence ≥ 2 (a &lt; b &amp; c)"));
    // Ids are slugged, not escaped into attributes.
    assert!(html.contains("<section id=\"sec-x_y\">"));
}

#[test]
fn summary_comes_first_then_errata_then_sections() {
    let r = sample_report();
    let html = to_html(&r, None);
    let summary = html.find("<section id=\"summary\"").unwrap();
    let errata = html.find("<section id=\"errata\"").unwrap();
    let sections: Vec<usize> = html.match_indices("<section ").map(|(i, _)| i).collect();
    assert_eq!(sections[0], summary);
    assert_eq!(sections[1], errata);
    assert_eq!(sections.len(), 2 + r.sections.len());
    // The summary table lists every check, coloured by result and verdict.
    let s = &html[summary..errata];
    assert_eq!(s.matches("<tr class=\"pass\">").count(), 1);
    // an inconclusive check (C3) neither passes nor fails
    assert_eq!(s.matches("<tr class=\"fail\">").count(), 2);
    assert_eq!(s.matches("<tr class=\"n/a\">").count(), 1);
    assert!(s.contains("<li class=\"pass\">1 passed</li>"));
    assert!(s.contains("<li class=\"fail\">2 failed</li>"));
    assert!(s.contains("<td class=\"verdict inconclusive\">inconclusive</td>"));
    assert!(s.contains("<a href=\"#check-C2\">C2</a>"));
    assert!(html.contains("<tr id=\"check-C2\" class=\"fail\">"));
    // Numbers: fmt_num in the cell, full precision in the tooltip; NaN as such.
    assert!(s.contains("title=\"8.660254037844386e-1\">0.866025</td>"));
    assert!(s.contains(">NaN</td>"));
    // Table of contents links every section.
    for sec in &r.sections {
        assert!(html.contains(&format!("<li><a href=\"#sec-{}\">", sec.id)));
    }
    // Errata table.
    let e = &html[errata..sections[2]];
    assert!(e.contains("Table 1, row 2") && e.contains("<td class=\"verdict fails\">fails</td>"));
}

#[test]
fn empty_report_renders() {
    let r = Report::new("empty", "test");
    let html = to_html(&r, None);
    check_html(&html);
    assert!(html.contains("No checks in this report."));
    assert!(!html.contains("id=\"errata\""));
    let mut r = r;
    r.sections.push(
        Section::new("s", "S").with_block(Block::CheckTable(vec![CheckRow {
            id: "only".into(),
            title: "t".into(),
            expected: 1.0.into(),
            measured: 1.0.into(),
            tolerance: crate::model::Tolerance::Absolute(0.0),
            pass: true,
            verdict: Verdict::Holds,
            note: String::new(),
            standing: Default::default(),
        }])),
    );
    assert!(to_html(&r, None).contains("<li class=\"total\">1 check</li>"));
}

#[test]
fn images_are_embedded() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("pic.svg"),
        "<?xml version=\"1.0\"?>\n<!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\" \"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\">\n<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"10\" height=\"10\"><rect width=\"10\" height=\"10\"/></svg>",
    )
    .unwrap();
    std::fs::write(dir.path().join("pic.png"), b"Man").unwrap();
    let mut r = Report::new("img", "test");
    r.sections.push(
        Section::new("i", "Images")
            .with_block(Block::Image("pic.svg".into(), "vector".into()))
            .with_block(Block::Image("pic.png".into(), "raster".into()))
            .with_block(Block::Image("missing.png".into(), "gone".into())),
    );
    let html = to_html(&r, Some(dir.path()));
    check_html(&html);
    assert!(html.contains("<svg width=\"10\" height=\"10\"><rect"));
    assert!(html.contains("src=\"data:image/png;base64,TWFu\""));
    assert!(html.contains("(not embedded: missing.png could not be read)"));
    assert!(!html.contains("http://"));
}

#[test]
fn base64_and_prose() {
    assert_eq!(base64(b"Man"), "TWFu");
    assert_eq!(base64(b"Ma"), "TWE=");
    assert_eq!(base64(b"M"), "TQ==");
    assert_eq!(base64(b""), "");
    assert_eq!(
        prose("para one\nstill one\n\n- a\n- b `c`\nafter"),
        "<p>para one still one</p>\n<ul>\n<li>a</li>\n<li>b <code>c</code></li>\n</ul>\n<p>after</p>\n"
    );
    assert_eq!(inline("a ` b"), "a ` b");
}

#[test]
fn lead_sections_come_before_the_summary() {
    let mut r = sample_report();
    r.sections.insert(
        0,
        Section::new("findings", "What this report found").with_intro("- one"),
    );
    r.lead_sections = 1;
    let html = to_html(&r, None);
    check_html(&html);
    let lead = html.find("<section id=\"sec-findings\"").unwrap();
    let summary = html.find("<section id=\"summary\"").unwrap();
    let rest = html
        .find(&format!("<section id=\"sec-{}\"", r.sections[1].id))
        .unwrap();
    assert!(lead < summary && summary < rest);
    let md = crate::markdown::render_markdown(&r);
    let (a, b) = (
        md.find("## What this report found").unwrap(),
        md.find("## Summary").unwrap(),
    );
    assert!(a < b);
    // every section is rendered once, charts still in document order
    assert_eq!(html.matches("<section ").count(), 2 + r.sections.len());
    assert_eq!(html.matches("<svg ").count(), r.charts().count());
    // all sections in the lead: the summary still follows them
    r.lead_sections = r.sections.len();
    let html = to_html(&r, None);
    assert_eq!(html.matches("<section id=\"summary\"").count(), 1);
}

#[test]
fn internal_links_render_and_other_brackets_stay_text() {
    assert_eq!(
        inline("see [the moduli](#sec-moduli), `x`"),
        "see <a href=\"#sec-moduli\">the moduli</a>, <code>x</code>"
    );
    // not an internal link: left as escaped text
    assert_eq!(inline("[a](http://x) <b>"), "[a](http://x) &lt;b&gt;");
    assert_eq!(inline("[a](#bad\"q)"), "[a](#bad&quot;q)");
}
