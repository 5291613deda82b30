//! Writes the report kit's sample report — every block and chart kind, made-up
//! data — to a directory (default `sample-report/`):
//!
//! ```text
//! cargo run -p latcon-report --example sample_report -- /tmp/sample
//! validation/report/scripts/render-report.sh /tmp/sample     # PNG screenshot
//! ```

use std::path::PathBuf;

use latcon_report::{sample::sample_report, write_report};

fn main() {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "sample-report".into()),
    );
    match write_report(&dir, &sample_report()) {
        Ok(files) => {
            println!("wrote {}", files.html.display());
            for p in files.problems {
                println!("note: {p}");
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
