//! The report's "idealness" (Eq. 8): how far a design is from an easy-to-build one.
//!
//! `idealness = sum importance * |(input - ideal) / size|^power` over the 12 parameters, with the
//! ideal values, importances, sizes and powers of `find_vars` (listing 3b). These differ from the
//! report's Table 2 in several places (Table 2: p0 importance .8, r_m ideal "1.6"; the code: p0x .2
//! and p0y .4 with power 3, r_m ideal 0.16); the code's table is the one the optimizer used, so it
//! is the one kept here, for the faithful and the corrected model alike.
//!
//! The sum is >= 0 (0 is ideal). `find_vars` returns it negated, and `rolling_check_general`
//! divides that by [`IDEALNESS_SCALE`] = 160 (the text says "multiplied by -160"; the code
//! divides the already negated value), so `fitness = work - idealness / 160` ([`fitness`]).

use std::f64::consts::PI;

use super::octave;

/// One row of the Eq. 8 table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealnessTerm {
    /// The listing's variable name.
    pub name: &'static str,
    /// The ideal value, in the parameter's unit.
    pub ideal: f64,
    /// The importance (weight), unitless.
    pub importance: f64,
    /// The nominal size that normalises the distance, in the parameter's unit.
    pub size: f64,
    /// The power the normalised distance is raised to.
    pub power: i32,
}

const fn term(
    name: &'static str,
    ideal: f64,
    importance: f64,
    size: f64,
    power: i32,
) -> IdealnessTerm {
    IdealnessTerm {
        name,
        ideal,
        importance,
        size,
        power,
    }
}

/// The Eq. 8 table of `find_vars`, in its order (the order of the sum).
pub const IDEALNESS_TABLE: [IdealnessTerm; 12] = [
    term("mf", 1.0, 0.4, 0.3, 2),
    term("mm", 1.3, 0.2, 0.4, 2),
    term("pox", 0.0, 0.2, 0.05, 3),
    term("poy", 0.0, 0.4, 0.05, 3),
    term("l", 0.4, 0.2, 0.2, 2),
    term("n", 4.0, 0.4, 3.0, 3),
    term("r1", 0.0, 0.2, 1.0, 2),
    term("r2", 0.0, 0.2, 1.0, 2),
    term("rm", 0.16, 0.4, 0.05, 2),
    term("mu", 0.2, 0.6, 0.4, 4),
    term("phi", 0.0, 0.0, PI, 2),
    term("omega", 4.0 * PI, 1.0, 20.0, 2),
];

/// `rolling_check_general`'s divisor of the (negated) idealness.
pub const IDEALNESS_SCALE: f64 = 160.0;

/// The 12 parameters as `find_vars` defines them (before the `po` and `r` scalings).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealnessParams {
    /// Frame mass m_f, in kg.
    pub mf: f64,
    /// Moving mass m_m, in kg.
    pub mm: f64,
    /// Ellipse centre, x, relative (Eq. 5: a fraction of the space available), unitless.
    pub pox: f64,
    /// Ellipse centre, y, relative, unitless.
    pub poy: f64,
    /// Edge length l, in m.
    pub l: f64,
    /// Number of sides n (the listing uses `abs(n)`).
    pub n: f64,
    /// Ellipse radius r1, relative (Eq. 6), unitless.
    pub r1: f64,
    /// Ellipse radius r2, relative, unitless.
    pub r2: f64,
    /// Moving-mass radius r_m, in m.
    pub rm: f64,
    /// Friction coefficient mu, unitless.
    pub mu: f64,
    /// Ellipse angle phi, in rad.
    pub phi: f64,
    /// Drive frequency omega, in rad/s.
    pub omega: f64,
}

impl IdealnessParams {
    /// The values in table order (`n` as `abs(n)`, as the listing does).
    pub fn values(&self) -> [f64; 12] {
        [
            self.mf,
            self.mm,
            self.pox,
            self.poy,
            self.l,
            self.n.abs(),
            self.r1,
            self.r2,
            self.rm,
            self.mu,
            self.phi,
            self.omega,
        ]
    }
}

/// The 12 terms `importance * |(x - ideal) / size|^power`, in table order.
///
/// Evaluated as the listing does, `pow((x - ideal) / size, power) * importance` with Octave's
/// scalar power (the C library `pow`), so the faithful port reproduces Octave bit for bit. The
/// listing writes `abs(..)` only for the odd powers; `pow` of a negative base with an even
/// integer power equals that of its absolute value exactly, so one formula serves all rows.
pub fn idealness_terms(params: &IdealnessParams) -> [f64; 12] {
    let values = params.values();
    let mut terms = [0.0; 12];
    for ((out, x), row) in terms.iter_mut().zip(values).zip(IDEALNESS_TABLE) {
        let distance = ((x - row.ideal) / row.size).abs();
        *out = octave::pow(distance, f64::from(row.power)) * row.importance;
    }
    terms
}

/// Eq. 8: the idealness, the sum of [`idealness_terms`] in table order; >= 0, 0 is ideal.
pub fn idealness(params: &IdealnessParams) -> f64 {
    idealness_terms(params)
        .iter()
        .fold(0.0, |sum, term| sum + term)
}

/// The continuous test's fitness: `work - idealness / 160` (`rolling_check_general`:
/// `fitness = work + (0 - idealness) / 160`).
pub fn fitness(work: f64, idealness: f64) -> f64 {
    work + (0.0 - idealness) / IDEALNESS_SCALE
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hand sum of the fixtures README for `find_vars(zeros)`.
    #[test]
    fn hand_sum_for_the_zero_genome() {
        let p = IdealnessParams {
            mf: 0.7,
            mm: 1.0,
            pox: 0.08,
            poy: 0.026,
            l: 0.25,
            n: 8.0,
            r1: 0.33,
            r2: 0.0,
            rm: 0.36,
            mu: 0.7,
            phi: 0.12,
            omega: 11.5,
        };
        let t = idealness_terms(&p);
        let hand = [
            0.4, 0.1125, 0.8192, 0.0562432, 0.1125, 0.9481481, 0.02178, 0.0, 6.4, 1.4648438, 0.0,
            0.0028429,
        ];
        for (a, b) in t.iter().zip(hand) {
            assert!((a - b).abs() < 1e-6, "{a} vs {b}");
        }
        assert!((idealness(&p) - 10.338057963866067).abs() < 1e-12);
    }
}
