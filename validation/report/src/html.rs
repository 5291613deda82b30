//! `index.html`: one self-contained page that works offline.
//!
//! * CSS is inline; there are no scripts, web fonts or external URLs.
//! * Charts are **inlined** as `<svg>` elements (the same SVG text that is
//!   written to `charts/<name>.svg`), so the page alone suffices; each
//!   figure also links the relative `charts/<name>.svg` file. Inlining
//!   strips the XML prolog/doctype and the `xmlns` attributes, which HTML5
//!   does not need — the page then contains no `http://` string at all.
//! * [`Block::Image`] files are read from the report directory: SVG is
//!   inlined the same way, PNG/JPEG/GIF/WebP embedded as `data:` URIs.
//! * Order: header, table of contents, **summary** (counts and all checks),
//!   errata, then the sections.
//! * All user text is HTML-escaped; numbers use [`fmt_num`] (full precision
//!   in the cell's `title` tooltip).

use std::path::Path;

use super::format::{escape_html as esc, fmt_num};
use super::model::{
    check_anchor, erratum_anchor, section_anchor, Block, ChartRef, CheckRow, Datum, Report,
    Summary, Table, Verdict,
};

/// A chart rendered to SVG with its file path relative to the report dir.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderedChart {
    /// `charts/<name>.svg`.
    pub file: String,
    pub svg: String,
    pub warnings: Vec<String>,
}

/// Renders every chart of `report`, in [`Report::charts`] order.
pub fn render_charts(report: &Report) -> Vec<RenderedChart> {
    report
        .charts()
        .zip(report.chart_files())
        .map(|(c, file)| RenderedChart {
            file,
            svg: c.spec.render(),
            warnings: c.spec.warnings(),
        })
        .collect()
}

/// The page, rendering the charts itself; images are resolved against
/// `base_dir` (if `None`, they are linked, not embedded).
pub fn to_html(report: &Report, base_dir: Option<&Path>) -> String {
    render_html(report, &render_charts(report), base_dir)
}

const CSS: &str = r#"
:root { --pass: #e6f4ea; --pass-ink: #137333; --fail: #fce8e6; --fail-ink: #a50e0e;
        --unk: #fef7e0; --unk-ink: #8a5a00; --rule: #d0d4d9; --ink: #1f2328; --muted: #59636e; }
* { box-sizing: border-box; }
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", "Liberation Sans", sans-serif;
       color: var(--ink); margin: 0 auto; max-width: 1200px; padding: 1rem 1.5rem 3rem; line-height: 1.45; }
h1 { font-size: 1.8rem; margin: 0.5rem 0 0.2rem; }
h2 { font-size: 1.35rem; border-bottom: 1px solid var(--rule); padding-bottom: 0.2rem; margin-top: 2.2rem; }
.generated { color: var(--muted); margin-top: 0; }
nav#toc { background: #f6f8fa; border: 1px solid var(--rule); border-radius: 6px; padding: 0.4rem 1.2rem; }
nav#toc h2 { border: 0; margin: 0.4rem 0; font-size: 1.05rem; }
nav#toc ol { margin: 0.2rem 0 0.5rem; }
a { color: #0b57d0; }
code { font-family: "DejaVu Sans Mono", ui-monospace, monospace; background: #f0f2f4; padding: 0 0.25em; border-radius: 3px; }
table { border-collapse: collapse; margin: 0.8rem 0; font-size: 0.92rem; }
caption { caption-side: top; text-align: left; font-weight: 600; padding: 0.2rem 0; }
th, td { border: 1px solid var(--rule); padding: 0.25rem 0.5rem; vertical-align: top; }
th { background: #f0f2f4; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.pass td.result, td.result.pass { background: var(--pass); color: var(--pass-ink); font-weight: 600; }
tr.fail td.result, td.result.fail { background: var(--fail); color: var(--fail-ink); font-weight: 600; }
td.verdict.holds { background: var(--pass); color: var(--pass-ink); }
td.verdict.fails { background: var(--fail); color: var(--fail-ink); }
td.verdict.inconclusive { background: var(--unk); color: var(--unk-ink); }
tr.fail { background: #fff8f7; }
td.result.n\/a { background: var(--inconclusive, #fff4d6); }
.counts { display: flex; flex-wrap: wrap; gap: 0.5rem; padding: 0; list-style: none; }
.counts li { border-radius: 999px; padding: 0.15rem 0.8rem; background: #f0f2f4; font-weight: 600; }
.counts li.pass, .counts li.holds { background: var(--pass); color: var(--pass-ink); }
.counts li.fail, .counts li.fails { background: var(--fail); color: var(--fail-ink); }
.counts li.inconclusive { background: var(--unk); color: var(--unk-ink); }
figure { margin: 1.2rem 0; }
figure .svg svg, figure img { max-width: 100%; height: auto; border: 1px solid #eceef0; }
figcaption { color: var(--muted); font-size: 0.92rem; margin-top: 0.3rem; }
ul.warnings { color: var(--fail-ink); font-size: 0.9rem; margin: 0.2rem 0; }
table.kv th { font-weight: 600; }
.note { color: var(--muted); }
footer { margin-top: 3rem; color: var(--muted); font-size: 0.85rem; border-top: 1px solid var(--rule); padding-top: 0.5rem; }
@media print { nav#toc { display: none; } h2 { break-after: avoid; } figure, table { break-inside: avoid; } }
"#;

/// The page, with pre-rendered `charts` (one per [`Report::charts`] entry,
/// in order, as from [`render_charts`]).
pub fn render_html(report: &Report, charts: &[RenderedChart], base_dir: Option<&Path>) -> String {
    let summary = report.summary();
    let mut h =
        String::with_capacity(64 * 1024 + charts.iter().map(|c| c.svg.len()).sum::<usize>());
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    h.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    h.push_str(&format!("<title>{}</title>\n", esc(&report.title)));
    h.push_str(&format!("<style>{CSS}</style>\n</head>\n<body>\n"));
    h.push_str(&format!(
        "<header>\n<h1>{}</h1>\n<p class=\"generated\">Generated by {}</p>\n</header>\n",
        esc(&report.title),
        esc(&report.generated_by)
    ));
    // Table of contents.
    h.push_str("<nav id=\"toc\" aria-label=\"Contents\">\n<h2>Contents</h2>\n<ol>\n");
    let lead = report.lead_sections.min(report.sections.len());
    let toc_entry = |h: &mut String, s: &super::model::Section| {
        h.push_str(&format!(
            "<li><a href=\"#{}\">{}</a></li>\n",
            section_anchor(&s.id),
            esc(&s.title)
        ));
    };
    for s in &report.sections[..lead] {
        toc_entry(&mut h, s);
    }
    h.push_str("<li><a href=\"#summary\">Summary</a></li>\n");
    if !report.errata.is_empty() {
        h.push_str("<li><a href=\"#errata\">Errata</a></li>\n");
    }
    for s in &report.sections[lead..] {
        toc_entry(&mut h, s);
    }
    h.push_str("</ol>\n</nav>\n<main>\n");
    let mut chart_index = 0;
    for (i, s) in report.sections.iter().enumerate() {
        if i == lead {
            summary_section(&mut h, &summary);
            errata_section(&mut h, report);
        }
        h.push_str(&format!(
            "<section id=\"{}\">\n<h2>{}</h2>\n",
            section_anchor(&s.id),
            esc(&s.title)
        ));
        h.push_str(&prose(&s.intro));
        for b in &s.blocks {
            match b {
                Block::Paragraph(p) => h.push_str(&prose(p)),
                Block::Table(t) => table(&mut h, t),
                Block::Chart(c) => {
                    chart(&mut h, c, charts.get(chart_index));
                    chart_index += 1;
                }
                Block::Image(path, caption) => image(&mut h, path, caption, base_dir),
                Block::CheckTable(rows) => check_table(&mut h, rows),
                Block::KeyValues(kv) => key_values(&mut h, kv),
            }
        }
        h.push_str("</section>\n");
    }
    if lead == report.sections.len() {
        summary_section(&mut h, &summary);
        errata_section(&mut h, report);
    }
    h.push_str("</main>\n");
    h.push_str(&format!(
        "<footer>{} — {} checks, {} passed, {} failed.</footer>\n</body>\n</html>\n",
        esc(&report.generated_by),
        summary.checks,
        summary.passed,
        summary.failed
    ));
    h
}

fn summary_section(h: &mut String, s: &Summary) {
    h.push_str("<section id=\"summary\">\n<h2>Summary</h2>\n<ul class=\"counts\">\n");
    let count = |h: &mut String, class: &str, n: usize, what: &str| {
        h.push_str(&format!("<li class=\"{class}\">{n} {what}</li>\n"));
    };
    count(
        h,
        "total",
        s.checks,
        if s.checks == 1 { "check" } else { "checks" },
    );
    count(h, "pass", s.passed, "passed");
    count(h, "fail", s.failed, "failed");
    count(h, "holds", s.holds, "claims hold");
    count(h, "fails", s.fails, "claims fail");
    count(h, "inconclusive", s.inconclusive, "inconclusive");
    count(h, "derived", s.derived, "derived (not counted)");
    count(
        h,
        "informational",
        s.informational,
        "informational (not counted)",
    );
    count(
        h,
        "errata",
        s.errata,
        if s.errata == 1 { "erratum" } else { "errata" },
    );
    h.push_str("</ul>\n");
    if s.rows.is_empty() {
        h.push_str("<p class=\"note\">No checks in this report.</p>\n</section>\n");
        return;
    }
    h.push_str("<table class=\"checks summary\">\n<thead><tr><th>id</th><th>check</th><th>section</th><th>expected</th><th>measured</th><th>tolerance</th><th>deviation</th><th>result</th><th>verdict</th></tr></thead>\n<tbody>\n");
    for r in &s.rows {
        let c = &r.check;
        let pf = pass_class(c);
        h.push_str(&format!(
            "<tr class=\"{pf}\"><td><a href=\"#{}\">{}</a></td><td>{}</td><td><a href=\"#{}\">{}</a></td>{}{}<td>{}</td><td class=\"num\">{}</td><td class=\"result {pf}\">{pf}</td><td class=\"verdict {v}\">{}</td></tr>\n",
            r.anchor,
            esc(&c.id),
            esc(&c.title),
            section_anchor(&r.section_id),
            esc(&r.section_title),
            datum_td(&c.expected),
            datum_td(&c.measured),
            esc(&c.tolerance.display()),
            esc(&c.deviation_display()),
            esc(&c.verdict_shown()),
            v = c.verdict.label(),
        ));
    }
    h.push_str("</tbody>\n</table>\n</section>\n");
}

fn errata_section(h: &mut String, report: &Report) {
    if report.errata.is_empty() {
        return;
    }
    h.push_str("<section id=\"errata\">\n<h2>Errata</h2>\n<p>Values printed in the source that the measurements do not reproduce.</p>\n");
    h.push_str("<table class=\"errata\">\n<thead><tr><th>id</th><th>claim</th><th>where</th><th>printed</th><th>measured</th><th>verdict</th><th>note</th></tr></thead>\n<tbody>\n");
    for e in &report.errata {
        h.push_str(&format!(
            "<tr id=\"{}\"><td>{}</td><td>{}</td><td>{}</td>{}{}<td class=\"verdict {v}\">{v}</td><td>{}</td></tr>\n",
            erratum_anchor(&e.id),
            esc(&e.id),
            esc(&e.claim),
            esc(&e.location),
            datum_td(&e.printed),
            datum_td(&e.measured),
            esc(&e.note),
            v = e.verdict.label(),
        ));
    }
    h.push_str("</tbody>\n</table>\n</section>\n");
}

/// Result class of a check: `pass`, `fail`, or `n/a` for an inconclusive
/// check (no pass/fail statement is possible).
fn pass_class(c: &CheckRow) -> &'static str {
    match (c.verdict, c.pass) {
        (Verdict::Inconclusive, _) => "n/a",
        (_, true) => "pass",
        (_, false) => "fail",
    }
}

/// A `<td>` for a datum: numbers right-aligned with full precision as tooltip.
fn datum_td(d: &Datum) -> String {
    match d {
        Datum::Number(x) => format!(
            "<td class=\"num\" title=\"{}\">{}</td>",
            esc(&format!("{x:e}")),
            esc(&fmt_num(*x))
        ),
        Datum::Int(_) => format!("<td class=\"num\">{}</td>", esc(&d.display())),
        _ => format!("<td>{}</td>", esc(&d.display())),
    }
}

fn check_table(h: &mut String, rows: &[CheckRow]) {
    h.push_str("<table class=\"checks\">\n<thead><tr><th>id</th><th>check</th><th>expected</th><th>measured</th><th>tolerance</th><th>deviation</th><th>result</th><th>verdict</th><th>note</th></tr></thead>\n<tbody>\n");
    for c in rows {
        let pf = pass_class(c);
        h.push_str(&format!(
            "<tr id=\"{}\" class=\"{pf}\"><td>{}</td><td>{}</td>{}{}<td>{}</td><td class=\"num\">{}</td><td class=\"result {pf}\">{pf}</td><td class=\"verdict {v}\">{v}</td><td>{}</td></tr>\n",
            check_anchor(&c.id),
            esc(&c.id),
            esc(&c.title),
            datum_td(&c.expected),
            datum_td(&c.measured),
            esc(&c.tolerance.display()),
            esc(&c.deviation_display()),
            esc(&c.shown_note()),
            v = c.verdict.label(),
        ));
    }
    h.push_str("</tbody>\n</table>\n");
}

fn table(h: &mut String, t: &Table) {
    let ncol = t
        .rows
        .iter()
        .map(Vec::len)
        .chain(std::iter::once(t.columns.len()))
        .max()
        .unwrap_or(0);
    h.push_str("<table class=\"data\">\n");
    if !t.caption.is_empty() {
        h.push_str(&format!("<caption>{}</caption>\n", esc(&t.caption)));
    }
    h.push_str("<thead><tr>");
    for k in 0..ncol {
        let name = t.columns.get(k).map(String::as_str).unwrap_or("");
        h.push_str(&format!("<th>{}</th>", esc(name)));
    }
    h.push_str("</tr></thead>\n<tbody>\n");
    for row in &t.rows {
        h.push_str("<tr>");
        for k in 0..ncol {
            h.push_str(&datum_td(row.get(k).unwrap_or(&Datum::Null)));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</tbody>\n</table>\n");
}

fn key_values(h: &mut String, kv: &[(String, Datum)]) {
    h.push_str("<table class=\"kv\">\n<tbody>\n");
    for (k, v) in kv {
        h.push_str(&format!("<tr><th>{}</th>{}</tr>\n", esc(k), datum_td(v)));
    }
    h.push_str("</tbody>\n</table>\n");
}

fn chart(h: &mut String, c: &ChartRef, rendered: Option<&RenderedChart>) {
    h.push_str(&format!(
        "<figure class=\"chart\" id=\"chart-{}\">\n<div class=\"svg\">\n",
        esc(&super::format::slug(&c.name, "chart"))
    ));
    let rendered_owned;
    let rc = match rendered {
        Some(r) => r,
        None => {
            rendered_owned = RenderedChart {
                file: String::new(),
                svg: c.spec.render(),
                warnings: c.spec.warnings(),
            };
            &rendered_owned
        }
    };
    h.push_str(&inline_svg(&rc.svg));
    h.push_str("</div>\n<figcaption>");
    let caption = if c.caption.is_empty() {
        c.spec.title()
    } else {
        &c.caption
    };
    h.push_str(&inline(caption));
    if !rc.file.is_empty() {
        h.push_str(&format!(" <a href=\"{}\">(SVG file)</a>", esc(&rc.file)));
    }
    h.push_str("</figcaption>\n");
    if !rc.warnings.is_empty() {
        h.push_str("<ul class=\"warnings\">\n");
        for w in &rc.warnings {
            h.push_str(&format!("<li>{}</li>\n", esc(w)));
        }
        h.push_str("</ul>\n");
    }
    h.push_str("</figure>\n");
}

fn image(h: &mut String, path: &str, caption: &str, base_dir: Option<&Path>) {
    h.push_str("<figure class=\"image\">\n");
    let lower = path.to_ascii_lowercase();
    let ext = lower.rsplit('.').next().unwrap_or("");
    let external = path.contains("://");
    let bytes = match base_dir {
        Some(dir) if !external => std::fs::read(dir.join(path)).ok(),
        _ => None,
    };
    let mime = match ext {
        "png" => Some("image/png"),
        "jpg" | "jpeg" => Some("image/jpeg"),
        "gif" => Some("image/gif"),
        "webp" => Some("image/webp"),
        _ => None,
    };
    match (bytes, ext) {
        (Some(b), "svg") => {
            h.push_str("<div class=\"svg\">\n");
            h.push_str(&inline_svg(&String::from_utf8_lossy(&b)));
            h.push_str("</div>\n");
        }
        (Some(b), _) if mime.is_some() => h.push_str(&format!(
            "<img alt=\"{}\" src=\"data:{};base64,{}\">\n",
            esc(caption),
            mime.unwrap_or_default(),
            base64(&b)
        )),
        _ if external => h.push_str(&format!(
            "<p class=\"note\">External image not embedded: {}</p>\n",
            esc(path)
        )),
        _ => h.push_str(&format!(
            "<img alt=\"{}\" src=\"{}\">\n<p class=\"note\">(not embedded: {} could not be read)</p>\n",
            esc(caption),
            esc(path),
            esc(path)
        )),
    }
    h.push_str(&format!(
        "<figcaption>{}</figcaption>\n</figure>\n",
        inline(caption)
    ));
}

/// SVG text ready to sit inside HTML: from the `<svg` tag on, without
/// `xmlns` / `xmlns:xlink` attributes (HTML5 puts `<svg>` in the SVG
/// namespace by itself).
pub fn inline_svg(svg: &str) -> String {
    let start = svg.find("<svg").unwrap_or(0);
    let s = &svg[start..];
    let mut out = String::with_capacity(s.len());
    // Only the opening tag carries the namespace declarations.
    let tag_end = s.find('>').map_or(s.len(), |i| i + 1);
    let (tag, rest) = s.split_at(tag_end);
    let mut t = tag.to_string();
    for attr in ["xmlns:xlink", "xmlns"] {
        while let Some(i) = t.find(&format!(" {attr}=\"")) {
            let value_start = i + attr.len() + 3;
            let end = t[value_start..]
                .find('"')
                .map_or(t.len(), |j| value_start + j + 1);
            t.replace_range(i..end, "");
        }
    }
    out.push_str(&t);
    out.push_str(rest);
    if !out.ends_with('\n') {
        out.push('\n');
    }
    out
}

/// Markdown-ish text to HTML: blank-line separated paragraphs, `- `/`* `
/// list items, `` `code` `` spans; everything else is escaped text.
pub fn prose(s: &str) -> String {
    let mut out = String::new();
    for block in s.split("\n\n").map(str::trim).filter(|b| !b.is_empty()) {
        let mut para: Vec<&str> = Vec::new();
        let mut items: Vec<&str> = Vec::new();
        let flush_para = |out: &mut String, para: &mut Vec<&str>| {
            if !para.is_empty() {
                out.push_str(&format!("<p>{}</p>\n", inline(&para.join(" "))));
                para.clear();
            }
        };
        let flush_items = |out: &mut String, items: &mut Vec<&str>| {
            if !items.is_empty() {
                out.push_str("<ul>\n");
                for it in items.iter() {
                    out.push_str(&format!("<li>{}</li>\n", inline(it)));
                }
                out.push_str("</ul>\n");
                items.clear();
            }
        };
        for line in block.lines().map(str::trim) {
            if let Some(item) = line.strip_prefix("- ").or_else(|| line.strip_prefix("* ")) {
                flush_para(&mut out, &mut para);
                items.push(item);
            } else {
                flush_items(&mut out, &mut items);
                para.push(line);
            }
        }
        flush_para(&mut out, &mut para);
        flush_items(&mut out, &mut items);
    }
    out
}

/// Inline text: escaped, with `` `code` `` spans (an unmatched backtick
/// stays literal) and internal links `[text](#anchor)`.
pub fn inline(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find("](#") {
        let Some(open) = rest[..i].rfind('[') else {
            break;
        };
        let Some(close) = rest[i + 3..].find(')') else {
            break;
        };
        let anchor = &rest[i + 3..i + 3 + close];
        if anchor.is_empty()
            || !anchor
                .chars()
                .all(|c| c.is_alphanumeric() || c == '-' || c == '_' || c == '.')
        {
            break;
        }
        out.push_str(&code_spans(&rest[..open]));
        out.push_str(&format!(
            "<a href=\"#{anchor}\">{}</a>",
            code_spans(&rest[open + 1..i])
        ));
        rest = &rest[i + 4 + close..];
    }
    out.push_str(&code_spans(rest));
    out
}

/// Escaped text with `` `code` `` spans.
fn code_spans(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find('`') {
        let Some(j) = rest[i + 1..].find('`') else {
            break;
        };
        out.push_str(&esc(&rest[..i]));
        out.push_str(&format!("<code>{}</code>", esc(&rest[i + 1..i + 1 + j])));
        rest = &rest[i + 2 + j..];
    }
    out.push_str(&esc(rest));
    out
}

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        out.push(A[(n >> 18) as usize & 63] as char);
        out.push(A[(n >> 12) as usize & 63] as char);
        out.push(if chunk.len() > 1 {
            A[(n >> 6) as usize & 63] as char
        } else {
            '='
        });
        out.push(if chunk.len() > 2 {
            A[n as usize & 63] as char
        } else {
            '='
        });
    }
    out
}

#[cfg(test)]
mod tests;
