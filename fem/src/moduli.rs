//! Continuum moduli and the named sets they come from (docs/design.md §6.1).
//!
//! Lives here: [`Moduli`] (the five continuum coefficients), [`ModuliSet`]
//! (where they come from: `si`, `lattice-exact`, `fitted`, `user`) and
//! [`ModuliRecord`] (which set was used, for which lattice constants, with
//! every value; serde-serialisable for reports).
//!
//! Every set is a function of the lattice constants `(k_l, kθ)`: spring
//! stiffness `k_l` (energy/length², the SI's nondimensionalisation sets it
//! to 1) and angular-spring stiffness `kθ` (energy; `kθ = k` there).

use latcon::SQRT3;

/// Continuum coefficients of `E = ∫ (2μH² + μ̄K) dA + E_stretch`.
///
/// Units: `splay`, `saddle_splay` are energies (like `kθ`); `area`,
/// `lame_lambda`, `shear` are energies per area (like `k_l`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Moduli {
    /// Splay (bending) modulus `μ > 0`.
    pub splay: f64,
    /// Saddle-splay (Gaussian) modulus `μ̄` (`< 0` for a stable sheet).
    pub saddle_splay: f64,
    /// 2D area (bulk) modulus `μ_s` of the area law `2μ_s ε²`.
    pub area: f64,
    /// 2D Lamé constant `λ` (St Venant–Kirchhoff, neo-Hookean).
    pub lame_lambda: f64,
    /// 2D shear modulus `μ_sh` (St Venant–Kirchhoff, neo-Hookean).
    pub shear: f64,
}

impl Moduli {
    /// 2D bulk modulus `λ + μ_sh` of the membrane laws (equals `area` in
    /// both lattice-derived sets).
    pub fn bulk(&self) -> f64 {
        self.lame_lambda + self.shear
    }
    /// 2D Poisson ratio `λ / (λ + 2μ_sh)` of the membrane laws.
    pub fn membrane_poisson_ratio(&self) -> f64 {
        self.lame_lambda / (self.lame_lambda + 2.0 * self.shear)
    }
    /// Bending Poisson ratio: comparing `2μH² + μ̄K` with the plate density
    /// `D(2H² − (1 − ν)K)` (Keller & Merchant 1991) gives `D = μ`,
    /// `(1 − ν)D = −μ̄`, so `ν = 1 + μ̄/μ` (`1/3` for both lattice sets).
    pub fn bending_poisson_ratio(&self) -> f64 {
        1.0 + self.saddle_splay / self.splay
    }
}

/// Where the continuum moduli come from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "set", rename_all = "kebab-case")]
pub enum ModuliSet {
    /// As printed in the paper's SI (eqs. moduli01 and k_l_mu_s):
    /// `μ = 3√3kθ/2`, `μ̄ = −√3kθ`, `μ_s = √3k_l/2`; Lamé constants from
    /// Seung & Nelson 1988, `λ = μ_sh = √3k_l/4`.
    Si,
    /// The SI's derivation redone with the true area per lattice point,
    /// `√3r0²/2` (docs/design.md §6.1): `μ = 3√3kθ/4`, `μ̄ = −√3kθ/2`,
    /// `λ = μ_sh = √3k_l/4`, `μ_s = λ + μ_sh = √3k_l/2`.
    LatticeExact,
    /// Values fitted to lattice probes by the validation harness (absolute
    /// values, for the `(k_l, kθ)` they were fitted at).
    Fitted(Moduli),
    /// Explicit values given by the user.
    User(Moduli),
}

impl ModuliSet {
    /// Short name used in scenes and outputs (`si`, `lattice-exact`,
    /// `fitted`, `user`).
    pub fn name(&self) -> &'static str {
        match self {
            ModuliSet::Si => "si",
            ModuliSet::LatticeExact => "lattice-exact",
            ModuliSet::Fitted(_) => "fitted",
            ModuliSet::User(_) => "user",
        }
    }

    /// The moduli for lattice constants `k_l` (spring stiffness) and
    /// `k_theta` (angular-spring stiffness). `Fitted` and `User` ignore
    /// them.
    pub fn moduli(&self, k_l: f64, k_theta: f64) -> Moduli {
        match *self {
            ModuliSet::Si => Moduli {
                splay: 1.5 * SQRT3 * k_theta,
                saddle_splay: -SQRT3 * k_theta,
                area: 0.5 * SQRT3 * k_l,
                lame_lambda: 0.25 * SQRT3 * k_l,
                shear: 0.25 * SQRT3 * k_l,
            },
            ModuliSet::LatticeExact => Moduli {
                splay: 0.75 * SQRT3 * k_theta,
                saddle_splay: -0.5 * SQRT3 * k_theta,
                area: 0.5 * SQRT3 * k_l,
                lame_lambda: 0.25 * SQRT3 * k_l,
                shear: 0.25 * SQRT3 * k_l,
            },
            ModuliSet::Fitted(m) | ModuliSet::User(m) => m,
        }
    }

    /// The set's name, the lattice constants and every value.
    pub fn record(&self, k_l: f64, k_theta: f64) -> ModuliRecord {
        ModuliRecord {
            set: self.name().to_string(),
            k_l,
            k_theta,
            moduli: self.moduli(k_l, k_theta),
        }
    }
}

impl std::str::FromStr for ModuliSet {
    type Err = String;
    /// Parses the value-free sets `si` and `lattice-exact` (the others carry
    /// values and come from a scene file or the fit).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "si" => Ok(ModuliSet::Si),
            "lattice-exact" => Ok(ModuliSet::LatticeExact),
            _ => Err(format!(
                "unknown moduli set '{s}' (expected 'si' or 'lattice-exact'; \
                 'fitted' and 'user' carry values)"
            )),
        }
    }
}

/// Which moduli a continuum model used: set name, lattice constants, values.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModuliRecord {
    /// `si`, `lattice-exact`, `fitted` or `user`.
    pub set: String,
    pub k_l: f64,
    pub k_theta: f64,
    #[serde(flatten)]
    pub moduli: Moduli,
}
