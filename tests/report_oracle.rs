//! The quick report's checks as a mutation-testing oracle (issue 25 item 4,
//! `validation/scripts/mutation-testing.sh`, docs/mutation-testing.md).
//!
//! A source mutant (made by cargo-mutants in a kernel file) is *killed* by
//! this oracle when a check that holds under the true model stops holding:
//! its verdict becomes `fails` or `inconclusive`, it disappears, or the
//! report cannot be built at all (an error or a panic).
//!
//! Lives here: one `#[test]`, switched by environment variables so that
//! `cargo test` (CI) is unaffected and fast:
//!
//! * neither variable set: prints that it skipped, and passes;
//! * `LATCON_REPORT_ORACLE_RECORD=<file>`: builds the quick report
//!   in-process (`latcon_cli::harness::build_report`, the same code as
//!   `latcon report --quick`, checks, built-in scenes and the quick Möbius
//!   study) and writes the ids whose verdict holds into `<file>`, one a
//!   line — run on the unmutated tree, this is the true model's list;
//! * `LATCON_REPORT_ORACLE=<file>`: builds the same report and fails,
//!   naming each id and its new verdict, when an id listed in `<file>`
//!   (blank lines and `#` comments ignored) does not hold.
//!
//! Verdicts are taken as [`latcon_cli::harness::mutants::verdicts_of`]
//! takes them for the built-in mutant table (check rows and errata; a
//! check row wins). The scaling series of the study, which needs the
//! `latcon` executable as a child process, is not measured here (as for
//! any library caller), so its rows are not among the ids.

use std::collections::BTreeMap;

use latcon_cli::harness::mutants::verdicts_of;
use latcon_cli::harness::{build_report, ReportOptions};
use latcon_report::Verdict;

/// The quick report's verdicts, by id, under whatever model the source
/// tree holds.
fn quick_verdicts() -> BTreeMap<String, Verdict> {
    let dir = tempfile::tempdir().expect("temporary directory");
    let options = ReportOptions {
        quick: true,
        quiet: true,
        ..ReportOptions::default()
    };
    let built = build_report(dir.path(), &options).expect("the quick report builds");
    verdicts_of(&built.report)
}

#[test]
fn quick_report_checks_that_hold_still_hold() {
    let record = std::env::var_os("LATCON_REPORT_ORACLE_RECORD");
    let oracle = std::env::var_os("LATCON_REPORT_ORACLE");
    if record.is_none() && oracle.is_none() {
        println!(
            "report oracle: skipped (set LATCON_REPORT_ORACLE=<file of ids that hold> or \
             LATCON_REPORT_ORACLE_RECORD=<file> to run it)"
        );
        return;
    }
    let verdicts = quick_verdicts();
    if let Some(path) = record {
        let holds: Vec<&str> = verdicts
            .iter()
            .filter(|(_, v)| **v == Verdict::Holds)
            .map(|(id, _)| id.as_str())
            .collect();
        assert!(!holds.is_empty(), "no check holds under this model");
        let mut text = String::from(
            "# ids whose verdict holds in the quick report (tests/report_oracle.rs)\n",
        );
        for id in &holds {
            text.push_str(id);
            text.push('\n');
        }
        std::fs::write(&path, text).expect("write the holds file");
        println!(
            "report oracle: recorded {} holding ids of {} into {}",
            holds.len(),
            verdicts.len(),
            std::path::Path::new(&path).display()
        );
    }
    if let Some(path) = oracle {
        let text = std::fs::read_to_string(&path).expect("read the holds file");
        let expected: Vec<&str> = text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .collect();
        assert!(!expected.is_empty(), "the holds file lists no id");
        let stopped: Vec<String> = expected
            .iter()
            .filter_map(|id| match verdicts.get(*id) {
                Some(Verdict::Holds) => None,
                Some(v) => Some(format!("{id}: {}", v.label())),
                None => Some(format!("{id}: absent")),
            })
            .collect();
        println!(
            "report oracle: {} of {} ids that hold under the true model still hold",
            expected.len() - stopped.len(),
            expected.len()
        );
        assert!(
            stopped.is_empty(),
            "checks that hold under the true model stopped holding:\n{}",
            stopped.join("\n")
        );
    }
}
