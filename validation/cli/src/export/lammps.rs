//! LAMMPS export of a lattice scene (issue 13, item 1): a data file with
//! atoms, bonds and angles, and input scripts that reproduce latcon's
//! lattice energy in LAMMPS and minimise it with LAMMPS's CG (the paper's
//! tool), plus a reader for the positions LAMMPS dumps back.
//!
//! Lives here: [`LammpsExport`] (built from a scene: the mesh, the start
//! positions, `k_l`, `kθ`), its writers [`LammpsExport::data_file`],
//! [`LammpsExport::energy_script`], [`LammpsExport::minimise_script`],
//! [`write`] (the directory, atomically) and [`parse_energies`] (the
//! `LATCON` lines the scripts print); the dump reader is the core's
//! `latcon::io::read_dump`.
//!
//! **Units and styles.** `units lj` (dimensionless, as latcon's scenes:
//! `w = 1`, `k_l = 1`), `atom_style angle`, no pair interaction. latcon's
//! springs `(k_l/2)(r − r₀)²` are `bond_style harmonic` with `K = k_l/2`
//! (LAMMPS's `E = K(r − r₀)²`), one bond type per distinct rest length;
//! its angular springs `(kθ/2)(θ − π)²` on straight triplets are
//! `angle_style harmonic` with `K = kθ/2`, `θ₀ = 180°`, the triplet's
//! centre as LAMMPS's atom 2. The Möbius seam needs nothing special: the
//! bonds and angles are those of latcon's mesh, whose seam is already
//! identified, and the positions are the embedded band (boundary `s s s`,
//! no periodic images). Energies are totals: `thermo_modify norm no`
//! (`units lj` normalises by the atom count by default).
//!
//! **Two caveats, documented in the the manual (docs/).** (1) `angle_style cosine`,
//! `E = K(1 + cos θ)`, is often used for straight chains; with `φ = π − θ`
//! it is `K(1 − cos φ) = K(φ²/2 − φ⁴/24 + …)`, so with `K = kθ` it agrees
//! with the harmonic form at second order and differs at O(φ⁴): softer for
//! large bends. (2) LAMMPS's harmonic angle force divides by `sin θ`,
//! clamped below at 0.001 (`angle_harmonic.cpp`, `SMALL`); for nearly
//! straight triplets (`φ < 10⁻³`, most of a flat-ish lattice) the force is
//! then wrong although the energy is right, so its CG sees inconsistent
//! forces exactly where latcon's bend-angle kernel (`atan2`) is exact.
//!
//! Only the paper's lattice (springs + angular springs) is exported; other
//! models are refused with a message naming the key.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use latcon::mesh::LatticeMesh;

/// A lattice scene ready for LAMMPS.
#[derive(Debug, Clone)]
pub struct LammpsExport {
    /// Scene name (file stems).
    pub name: String,
    /// Bonds `[i, j]` (0-based vertices) and their rest lengths.
    pub bonds: Vec<([usize; 2], f64)>,
    /// Straight triplets `[i, centre, j]`.
    pub angles: Vec<[usize; 3]>,
    /// Positions of the start.
    pub positions: Vec<[f64; 3]>,
    /// `k_l`.
    pub spring_stiffness: f64,
    /// `kθ`.
    pub bending_stiffness: f64,
    /// LAMMPS's `ftol`: the 2-norm of the global force vector (latcon's
    /// `gtol` on `‖∇E‖₂`).
    pub force_tolerance: f64,
    /// LAMMPS's `maxiter`.
    pub max_iterations: usize,
}

impl LammpsExport {
    /// From a mesh, start positions `x` (`3V`) and the lattice moduli.
    pub fn new(
        name: &str,
        mesh: &LatticeMesh,
        x: &[f64],
        spring_stiffness: f64,
        bending_stiffness: f64,
    ) -> Self {
        let bonds = mesh
            .mesh
            .edges()
            .iter()
            .copied()
            .zip(mesh.rest.edge_lengths.iter().copied())
            .collect();
        Self {
            name: name.to_string(),
            bonds,
            angles: mesh.triplets.clone(),
            positions: x.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect(),
            spring_stiffness,
            bending_stiffness,
            force_tolerance: 1e-8,
            max_iterations: 200_000,
        }
    }

    /// `<name>.data`: atoms, bonds, angles, coefficients.
    pub fn data_name(&self) -> String {
        format!("{}.data", self.name)
    }

    /// `in.<name>`: the start's energies (`run 0`).
    pub fn energy_script_name(&self) -> String {
        format!("in.{}", self.name)
    }

    /// `in.<name>.cg`: the CG minimisation.
    pub fn minimise_script_name(&self) -> String {
        format!("in.{}.cg", self.name)
    }

    /// `<name>.final.dump`: the CG's final positions.
    pub fn dump_name(&self) -> String {
        format!("{}.final.dump", self.name)
    }

    /// Distinct rest lengths (exact bits), in increasing order: bond type
    /// `t + 1` has rest length `types[t]`.
    fn bond_types(&self) -> Vec<f64> {
        let mut by_bits: BTreeMap<u64, f64> = BTreeMap::new();
        for &(_, r) in &self.bonds {
            by_bits.insert(r.to_bits(), r);
        }
        let mut types: Vec<f64> = by_bits.into_values().collect();
        types.sort_by(f64::total_cmp);
        types
    }

    /// The LAMMPS data file (`read_data`), coefficients included.
    pub fn data_file(&self) -> String {
        let types = self.bond_types();
        let type_of = |r: f64| {
            types
                .iter()
                .position(|t| t.to_bits() == r.to_bits())
                .unwrap()
        };
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &self.positions {
            for d in 0..3 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let margin = 1.0;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "latcon scene {}: bonds harmonic K = k_l/2, r0; angles harmonic K = ktheta/2, theta0 = 180; atoms: id molecule type x y z\n",
            self.name
        );
        let _ = writeln!(s, "{} atoms", self.positions.len());
        let _ = writeln!(s, "{} bonds", self.bonds.len());
        let _ = writeln!(s, "{} angles", self.angles.len());
        let _ = writeln!(s, "1 atom types");
        let _ = writeln!(s, "{} bond types", types.len());
        let _ = writeln!(s, "1 angle types\n");
        for (d, axis) in ["x", "y", "z"].iter().enumerate() {
            let _ = writeln!(
                s,
                "{:.17e} {:.17e} {axis}lo {axis}hi",
                lo[d] - margin,
                hi[d] + margin
            );
        }
        let _ = writeln!(s, "\nMasses\n\n1 1.0\n");
        let _ = writeln!(s, "Bond Coeffs # harmonic\n");
        for (t, r) in types.iter().enumerate() {
            let _ = writeln!(
                s,
                "{} {:.17e} {:.17e}",
                t + 1,
                0.5 * self.spring_stiffness,
                r
            );
        }
        let _ = writeln!(s, "\nAngle Coeffs # harmonic\n");
        let _ = writeln!(s, "1 {:.17e} 180.0", 0.5 * self.bending_stiffness);
        let _ = writeln!(s, "\nAtoms # angle\n");
        for (i, p) in self.positions.iter().enumerate() {
            let _ = writeln!(s, "{} 1 1 {:.17e} {:.17e} {:.17e}", i + 1, p[0], p[1], p[2]);
        }
        let _ = writeln!(s, "\nBonds\n");
        for (b, &([i, j], r)) in self.bonds.iter().enumerate() {
            let _ = writeln!(s, "{} {} {} {}", b + 1, type_of(r) + 1, i + 1, j + 1);
        }
        let _ = writeln!(s, "\nAngles\n");
        for (a, t) in self.angles.iter().enumerate() {
            let _ = writeln!(s, "{} 1 {} {} {}", a + 1, t[0] + 1, t[1] + 1, t[2] + 1);
        }
        s
    }

    /// Common preamble of both scripts.
    fn preamble(&self) -> String {
        format!(
            "# latcon scene {name}: springs (k_l = {kl:e}) and angular springs (ktheta = {kt:e})\n\
             units lj\n\
             atom_style angle\n\
             boundary s s s\n\
             bond_style harmonic\n\
             angle_style harmonic\n\
             read_data {data}\n\
             comm_modify cutoff 4.0\n\
             thermo_style custom step pe ebond eangle fnorm\n\
             thermo_modify norm no format float %.17g\n",
            name = self.name,
            data = self.data_name(),
            kl = self.spring_stiffness,
            kt = self.bending_stiffness,
        )
    }

    /// Evaluates the energy of the start (`run 0`) and prints
    /// `LATCON ebond <E_s> eangle <E_b>`.
    pub fn energy_script(&self) -> String {
        format!(
            "{}run 0\nprint \"LATCON ebond $(ebond:%.17g) eangle $(eangle:%.17g)\"\n",
            self.preamble()
        )
    }

    /// Minimises with LAMMPS's CG (energy tolerance off, force tolerance
    /// [`Self::force_tolerance`]), prints the energies before and after and
    /// dumps the final positions (`id x y z`, full precision, sorted).
    pub fn minimise_script(&self) -> String {
        format!(
            "{pre}run 0\n\
             print \"LATCON start ebond $(ebond:%.17g) eangle $(eangle:%.17g)\"\n\
             thermo 1000\n\
             min_style cg\n\
             minimize 0.0 {ftol:e} {maxiter} {maxeval}\n\
             print \"LATCON final ebond $(ebond:%.17g) eangle $(eangle:%.17g) fnorm $(fnorm:%.17g) iterations $(step)\"\n\
             write_dump all custom {dump} id x y z modify sort id format float %.17g\n",
            pre = self.preamble(),
            ftol = self.force_tolerance,
            maxiter = self.max_iterations,
            maxeval = 10 * self.max_iterations,
            dump = self.dump_name(),
        )
    }
}

/// Writes the data file and both scripts into `dir` (each atomically).
pub fn write(export: &LammpsExport, dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    latcon::io::write_atomic(dir.join(export.data_name()), export.data_file().as_bytes())?;
    latcon::io::write_atomic(
        dir.join(export.energy_script_name()),
        export.energy_script().as_bytes(),
    )?;
    latcon::io::write_atomic(
        dir.join(export.minimise_script_name()),
        export.minimise_script().as_bytes(),
    )?;
    Ok(())
}

/// The numbers of the last line of LAMMPS's output that starts with
/// `LATCON <tag>`, keyed by the word before each (e.g. `ebond`).
pub fn parse_energies(output: &str, tag: &str) -> Option<BTreeMap<String, f64>> {
    let prefix = if tag.is_empty() {
        "LATCON ".to_string()
    } else {
        format!("LATCON {tag} ")
    };
    let line = output.lines().rev().find(|l| l.starts_with(&prefix))?;
    let words: Vec<&str> = line[prefix.len()..].split_whitespace().collect();
    let mut out = BTreeMap::new();
    for pair in words.chunks(2) {
        if let [key, value] = pair {
            out.insert(key.to_string(), value.parse().ok()?);
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn energies_parse() {
        let out = "x\nLATCON final ebond 1.5 eangle 2.5e-3 fnorm 1e-9 iterations 42\n";
        let e = parse_energies(out, "final").unwrap();
        assert_eq!(e["ebond"], 1.5);
        assert_eq!(e["iterations"], 42.0);
        assert!(parse_energies(out, "start").is_none());
    }
}
