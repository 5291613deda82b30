//! Document-model tests: the summary over every check table, tolerances and
//! deviations, the untagged JSON of a datum, the problems (duplicate ids,
//! chart file names).

use super::*;

fn row(id: &str, pass: bool, verdict: Verdict) -> CheckRow {
    CheckRow {
        id: id.into(),
        title: format!("check {id}"),
        expected: 1.0.into(),
        measured: if pass { 1.0 } else { 2.0 }.into(),
        tolerance: Tolerance::Relative(1e-3),
        pass,
        verdict,
        note: String::new(),
        standing: Default::default(),
    }
}

#[test]
fn summary_counts_all_check_tables() {
    let mut r = Report::new("t", "g");
    r.sections.push(
        Section::new("a", "A")
            .with_block(Block::CheckTable(vec![
                row("a1", true, Verdict::Holds),
                row("a2", false, Verdict::Fails),
            ]))
            .with_block(Block::Paragraph("x".into()))
            .with_block(Block::CheckTable(vec![row(
                "a3",
                true,
                Verdict::Inconclusive,
            )])),
    );
    r.sections.push(
        Section::new("b", "B").with_block(Block::CheckTable(vec![row(
            "b1",
            false,
            Verdict::Holds,
        )])),
    );
    let s = r.summary();
    assert_eq!(
        (
            s.checks,
            s.passed,
            s.failed,
            s.holds,
            s.fails,
            s.inconclusive
        ),
        (4, 2, 2, 2, 1, 1)
    );
    let ids: Vec<_> = s.rows.iter().map(|r| r.check.id.as_str()).collect();
    assert_eq!(ids, ["a1", "a2", "a3", "b1"]);
    assert_eq!(s.rows[3].section_id, "b");
    assert_eq!(s.rows[1].anchor, "check-a2");
    assert_eq!(s.rows[1].deviation.unwrap().relative, Some(1.0));
    assert!(r.problems().is_empty());
}

#[test]
fn tolerance_acceptance_and_deviation() {
    let e = Datum::from(2.0);
    assert_eq!(
        Tolerance::Relative(0.01).accepts(&e, &2.01.into()),
        Some(true)
    );
    assert_eq!(
        Tolerance::Relative(0.01).accepts(&e, &2.1.into()),
        Some(false)
    );
    assert_eq!(
        Tolerance::Absolute(0.1).accepts(&e, &f64::NAN.into()),
        Some(false)
    );
    assert_eq!(Tolerance::None.accepts(&e, &2.0.into()), None);
    assert_eq!(Tolerance::Absolute(0.1).accepts(&e, &"x".into()), None);
    let mut r = row("x", false, Verdict::Fails);
    assert_eq!(r.deviation_display(), "rel. 1");
    r.tolerance = Tolerance::Absolute(0.5);
    assert_eq!(r.deviation_display(), "abs. 1");
    r.measured = "n/a".into();
    assert_eq!(r.deviation_display(), "—");
}

#[test]
fn datum_json_is_untagged_and_keeps_non_finite() {
    let v = vec![
        Datum::Null,
        true.into(),
        3i64.into(),
        0.5.into(),
        f64::INFINITY.into(),
        "text".into(),
    ];
    let s = serde_json::to_string(&v).unwrap();
    assert_eq!(s, r#"[null,true,3,0.5,"inf","text"]"#);
    let back: Vec<Datum> = serde_json::from_str(&s).unwrap();
    assert_eq!(back, v);
    assert_eq!(Datum::from(3.0).display(), "3");
    assert_eq!(Datum::Null.display(), "—");
}

#[test]
fn problems_list_duplicates_and_chart_files_are_unique() {
    use crate::charts::{ChartSpec, LineChart};
    let chart = |name: &str| {
        Block::Chart(ChartRef {
            name: name.into(),
            caption: String::new(),
            spec: ChartSpec::Line(LineChart::new("t", "x", "y")),
        })
    };
    let mut r = Report::new("t", "g");
    r.sections.push(
        Section::new("s", "S")
            .with_block(chart("c/1"))
            .with_block(chart("c/1"))
            .with_block(Block::CheckTable(vec![
                row("d", true, Verdict::Holds),
                row("d", true, Verdict::Holds),
            ])),
    );
    r.sections.push(Section::new("s", "again"));
    let p = r.problems();
    assert!(p.iter().any(|m| m == "duplicate section id `s`"), "{p:?}");
    assert!(p.iter().any(|m| m == "duplicate check id `d`"), "{p:?}");
    assert!(p.iter().any(|m| m == "duplicate chart id `c_1`"), "{p:?}");
    assert_eq!(r.chart_files(), ["charts/c_1.svg", "charts/c_1-2.svg"]);
}

/// Only counted rows enter the counts of independent facts; derived and
/// informational rows are counted apart, stay in the summary table, and
/// say why in their note. Fails for a summary that counts a derived or
/// informational row among the checks or their verdicts.
#[test]
fn summary_counts_independent_facts_only() {
    let derived = CheckRow {
        standing: Standing::Derived {
            restates: "a1".into(),
            algebra: "b = 2a".into(),
        },
        ..row("b", false, Verdict::Fails)
    };
    let informational = CheckRow {
        standing: Standing::Informational,
        ..row("c", false, Verdict::Inconclusive)
    };
    let mut r = Report::new("t", "g");
    r.sections
        .push(Section::new("a", "A").with_block(Block::CheckTable(vec![
            row("a1", true, Verdict::Holds),
            derived,
            informational,
        ])));
    let s = r.summary();
    assert_eq!(
        (s.checks, s.holds, s.fails, s.inconclusive, s.failed),
        (1, 1, 0, 0, 0)
    );
    assert_eq!((s.derived, s.informational, s.rows.len()), (1, 1, 3));
    assert_eq!(s.rows[1].check.verdict_shown(), "fails (derived)");
    assert!(s.rows[1].check.shown_note().starts_with("derived from a1"));
    assert_eq!(s.rows[2].check.verdict_shown(), "informational");
}
