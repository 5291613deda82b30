//! The graphene check's report section: the printed, recomputed and measured numbers side by side.

use super::*;
use crate::sections::*;
use latcon_report::{Block, Datum, Section, Table};

/// The graphene section (main text "Graphene").
pub fn graphene_section(r: &GrapheneResults) -> Section {
    let table = Table {
        caption: "Graphene: the paper's printed numbers, the same formulas recomputed, and the numbers that follow \
                  from the measured moduli."
            .into(),
        columns: vec![
            "quantity".into(),
            "unit".into(),
            "printed".into(),
            "recomputed (paper's formulas)".into(),
            "from measured moduli".into(),
            "verdict".into(),
        ],
        rows: r
            .table
            .iter()
            .map(|g| {
                vec![
                    Datum::Text(g.quantity.clone()),
                    Datum::Text(g.unit.clone()),
                    g.printed.into(),
                    g.recomputed.into(),
                    g.measured_moduli.into(),
                    Datum::Text(g.verdict.clone()),
                ]
            })
            .collect(),
    };
    Section::new("graphene", "Graphene mapping (main text, “Graphene”)")
        .with_intro(
            "The lattice constants and the width bound for k ≤ 1e-2 from the SI's formulas and from the \
             measured moduli, side by side (inputs: Y = 340 N/m, ν = 0.17, bending modulus 22·10⁻²⁰ N m).",
        )
        .with_block(Block::Table(table))
        .with_block(Block::CheckTable(check_rows(&r.results)))
}
