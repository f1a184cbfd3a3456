//! The report's MATLAB listings, ported operation by operation, quirks included.
//!
//! Three listings of the report's "Computer Code" appendix:
//! - [`single_value`]: "Matlab Code for Single Value test" (the yes/no and energy checks, with
//!   the continuous checks of Eq. 9-10 printed too), inputs [`SingleValueInputs`];
//! - [`find_vars`]: listing 3b, genes in [0, 1] -> parameters, and Eq. 8 (idealness);
//! - [`rolling_check_general`]: listing 3a, the GA's continuous value test (Eq. 9, 10, fitness).
//!
//! This module reproduces GNU Octave 7.3.0 running them to the last bit (`tests/
//! regress_octave_fixtures.rs`), which is why it is written in the listings' own operation order
//! and names. Do not "fix" anything here: the corrected physics is [`super::corrected`].
//!
//! # Conventions of the listings (kept)
//! 2D in the plane of the polygon, x forward, y up, z out of the plane; the frame's centroid at
//! the origin. `g = [0, 9.81, 0]` points *up* and both forces are negated instead:
//! `ff = -g*mf` (frame weight), `fm = -(g+a)*mm` (force of the moving mass on the frame, i.e.
//! m_m (g_vec - a) with g_vec pointing down). The moments are printed with opposite signs about
//! the two edges: `mef = -(M_E)` (> 0 tips *forward*) and `meb = +M_B` (> 0 tips *backward*),
//! M the physical z-moment, counter-clockwise positive. `F_up = ff_y + fm_y` is the vertical
//! force on the frame, i.e. minus the normal force. Lengths: the edge is always 1 in `ef`, `eb`,
//! `ri` ("metres" of a unit-edge frame), whatever `l` is.
//!
//! # Quirks reproduced (numbers of the fixtures README, `tests/fixtures/octave/README.md`)
//! 1. `F_up_max = -(mm+mf)*g(1,2)*01` in the single-value listing (`01` is 1: the full weight),
//!    `*0.01` in `rolling_check_general`.
//! 2. Eq. 10a clip as written: a value *equal* to `F_up_max` becomes `-0` (both masks 0), so its
//!    `mu_needed` is `+Inf` (or NaN if `F_side` is 0); `0 * exp(big)` can be NaN.
//! 3. The single-value listing computes the clipped `F_up2` and never uses it: its `mu_needed`
//!    divides by the unclipped `F_up`. `rolling_check_general` uses the clipped one.
//! 4. `max`/`min` skip NaN (`analytic/octave.rs`).
//! 5. `find_vars` returns `0 - sum` (negated idealness); `rolling_check_general` divides it by
//!    160 and adds it to `work`.
//! 6. Scalar ranges in `find_vars` (`mm`, `l`, `n`, `mu`) make genes g2, g5, g6, g10 inert;
//!    `n = ceil(...)`; `phi` has importance 0.
//! 7. `g./omega^2` is a vector: `po = [pox*(ri-rm), poy*(ri-rm-g/w^2) - g/w^2, 0]`.
//! 8. The single-value `po` transform is `po*ri - g/omega^2` (no `rm`, no sag in the scale).
//! 9. `if r<0` means "all elements < 0"; `-0 < 0` is false.
//! 10. Unit edge in `ef`, `eb`, `ri` (edge 1), but `ro = sqrt(ri^2 + (l/2)^2)` with `l = 0.25`,
//!     so `deltaEf` mixes units; `l` is unused by `rolling_check_general`.
//! 11. Time grid `0:1/(tsnum*omega):2*pi/omega`: `floor(2 pi tsnum) + 1` samples `i*h`; the
//!     last sample is not `2 pi/omega`.
//! 12. `start_tip = find(pt_tipping == min(pt_tipping))` keeps every tie (all samples if no
//!     `pt_x > 1/2`); `deltaEm` is then a vector and `if deltaEm > deltaEf` means all().
//! 13. `cross` of N x 3 arrays is row-wise only for N != 3.
//! 14. The moment signs above; `tip_check = (maxf - (maxb+|maxb|)/2)/ampf`.
//! 15. `work = |tip*fric| * (both > 0 ? 1 : -1)`: two negative checks give a negative work.
//! 16. `pf` divides by `fm_x` (Inf/NaN if it is 0).
//!
//! Scalar powers (`omega^2`, `x.^3`) call the C library `pow` exactly as Octave does; see
//! `analytic/octave.rs`.

use std::f64::consts::PI;

use super::idealness::{self, IdealnessParams};
use super::octave::{
    SkipNan, colon_elements, cross_listing, cross3, find_min_ties, if_all, min_skip_nan, pow,
};
use crate::error::{ModelError, check_positive};

/// The listings' gravity vector `g = [0, 9.81, 0]`, in m/s^2, pointing *up* (forces negated).
pub const G_LISTING: [f64; 3] = [0.0, 9.81, 0.0];

/// The largest time grid the port accepts (samples); `floor(2 pi tsnum) + 1` above this is an
/// input error, not an allocation.
pub const MAX_SAMPLES: usize = 10_000_000;

/// The listing's `type`: `'pgp'` (polygonal prism) or `'ph'` (platonic polyhedron).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolidKind {
    /// `'pgp'`: a regular n-gon prism with unit edge.
    Prism,
    /// `'ph'`: a platonic solid with n faces (4, 6, 8, 12, 20). The listing stops with an error
    /// in this branch; see [`polyhedron_branch`].
    Polyhedron,
}

/// Inputs of the single-value listing, in its units and with its meanings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleValueInputs {
    /// Edge length `l`, in m. Used only in `ro` (quirk 10): the geometry has edge 1.
    pub l: f64,
    /// Frame mass `mf`, in kg.
    pub mf: f64,
    /// Moving mass `mm`, in kg.
    pub mm: f64,
    /// Number of sides (prism) or faces (polyhedron) `n`.
    pub n: f64,
    /// Moving-mass radius `rm`, in the unit-edge length unit.
    pub rm: f64,
    /// `type`: prism or polyhedron.
    pub kind: SolidKind,
    /// Friction coefficient `mu`.
    pub mu: f64,
    /// Ellipse centre `po`, relative: multiplied by `ri` (quirk 8).
    pub po: [f64; 3],
    /// Ellipse radius `r1`, relative: multiplied by `ri - rm - pod`.
    pub r1: f64,
    /// Ellipse radius `r2`, relative.
    pub r2: f64,
    /// Ellipse angle `phi`, in rad (from the x axis).
    pub phi: f64,
    /// Drive frequency `omega`, in rad/s; > 0.
    pub omega: f64,
    /// Time steps per radian of `omega t`, `tsnum`; > 0.
    pub tsnum: f64,
}

impl SingleValueInputs {
    /// The values written in the listing (`l = .25`, `mf = .69`, `mm = 1`, `n = 8`,
    /// `rm = 0.35*1`, `'pgp'`, `mu = .5`, `po = [0.084,0.03,0]`, `r1 = 0.4`, `r2 = 0.03`,
    /// `phi = 0.17`, `omega = 11.5`, `tsnum = 10`).
    pub fn report() -> Self {
        Self {
            l: 0.25,
            mf: 0.69,
            mm: 1.0,
            n: 8.0,
            rm: 0.35 * 1.0,
            kind: SolidKind::Prism,
            mu: 0.5,
            po: [0.084, 0.03, 0.0],
            r1: 0.4,
            r2: 0.03,
            phi: 0.17,
            omega: 11.5,
            tsnum: 10.0,
        }
    }
}

/// The edge geometry a listing works with (unit-edge "metres").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ListingGeometry {
    /// `ef`: front edge relative to the centroid `[x, y, 0]`.
    pub ef: [f64; 3],
    /// `eb`: back edge relative to the centroid.
    pub eb: [f64; 3],
    /// `ri`: inradius.
    pub ri: f64,
}

impl ListingGeometry {
    /// The `'pgp'` branch: `ef = 1/2*[1,-1/tan(pi/n),0]`, `eb = ef.*[-1,1,1]`,
    /// `ri = 1/(2*tan(pi/n))` (edge 1 whatever `l` is).
    pub fn prism(n: f64) -> Self {
        let tan = (PI / n).tan();
        let half = 1.0 / 2.0;
        let ef = [half * 1.0, half * (-1.0 / tan), half * 0.0];
        // eb = ef.*[-1,1,1]; multiplying by +-1 is exact, so this is the same double.
        let eb = [-ef[0], ef[1], ef[2]];
        Self {
            ef,
            eb,
            ri: 1.0 / (2.0 * tan),
        }
    }
}

/// The statement at which Octave (7.3) stops the single-value listing for `type = 'ph'`.
pub const POLYHEDRON_LISTING_ERROR: &str = "the single-value listing stops in its 'ph' branch at \
     `rfs = 1/(2*sin(pi/[3,4,3,5,3]))`: operator /: nonconformant arguments (op1 is 1x1, op2 is \
     1x5); had it passed, `ro = sqrt(ri^2+(l/2)^2)` and `po = po*ri-g/omega^2` would fail too, \
     because `ri` stays a 1x5 vector";

/// The polyhedron (`'ph'`) branch of the single-value listing, as written.
///
/// ```text
/// switch n: 4 -> nn = 1, 6 -> 2, 8 -> 3, 12 -> 4, 20 -> 5, otherwise error
/// y = 2*cos(pi/5); z = 2*sin(pi/5);
/// ri  = 1*[1/sqrt(24), .5, 1/sqrt(6), y^2/(2*z), y^2/(2*sqrt(3))];
/// rfi = 1*[sqrt(3)/6, .5, sqrt(3)/6, 1/z, sqrt(3)/6];
/// rfs = 1/(2*sin(pi/[3,4,3,5,3]));
/// ef = [rfi(nn), -ri(nn), 0];  eb = [rfs(nn), -ri(nn), 0];
/// ```
///
/// The branch cannot run (checked in Octave 7.3): `1/[...]` is a matrix right division of a
/// scalar by a 1x5 vector (an error, [`POLYHEDRON_LISTING_ERROR`]); and `ri` remains the 1x5
/// table, so `ri^2` (matrix power of a non-square matrix) and `po*ri` (1x3 times 1x5) fail
/// next. Had it run with `./` and `ri(nn)`, it would still be wrong in places:
/// - `rfi(4) = 1/z = 1/(2 sin 36 deg) = 0.8507` is the pentagon's circumradius; the
///   dodecahedron's face inradius is `1/(2 tan 36 deg) = 0.6882`;
/// - `eb = [+rfs, ...]` puts the "back edge" in front of the centroid (x > 0);
/// - `rfs` is the face circumradius: right for the vertex opposite an edge of a triangle or
///   pentagon face, wrong for the cube, whose back edge is at 0.5, not 0.7071.
///
/// The inradii and the other face inradii are right (`1/sqrt(24)`, `.5`, `1/sqrt(6)`,
/// `y^2/(2z) = 1.1135`, `y^2/(2 sqrt 3) = 0.7558`; `sqrt(3)/6`, `.5`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolyhedronBranch {
    /// `nn`, the listing's 1-based index into the tables.
    pub nn: usize,
    /// `ri`: inradius table, unit edge (tetra, cube, octa, dodeca, icosa).
    pub ri: [f64; 5],
    /// `rfi`: face inradius table (row 4 is wrong, see above).
    pub rfi: [f64; 5],
    /// What `rfs` would be with `./`: `1./(2*sin(pi/[3,4,3,5,3]))`, the face circumradii.
    pub rfs_elementwise: [f64; 5],
}

impl PolyhedronBranch {
    /// The smallest repair that lets the rest of the listing run: `./` in `rfs` and `ri(nn)`
    /// for `ri`; `ef = [rfi(nn), -ri(nn), 0]`, `eb = [rfs(nn), -ri(nn), 0]` as written (with
    /// their errors). This is *not* what the listing does; it stops.
    pub fn repaired_geometry(&self) -> ListingGeometry {
        let k = self.nn - 1;
        ListingGeometry {
            ef: [self.rfi[k], -self.ri[k], 0.0],
            eb: [self.rfs_elementwise[k], -self.ri[k], 0.0],
            ri: self.ri[k],
        }
    }
}

/// The `'ph'` branch's tables for `n` faces; the listing's own error for any other `n`.
pub fn polyhedron_branch(n: f64) -> Result<PolyhedronBranch, ModelError> {
    let nn = match n {
        4.0 => 1,
        6.0 => 2,
        8.0 => 3,
        12.0 => 4,
        20.0 => 5,
        _ => {
            return Err(ModelError::range(
                "n",
                n,
                "4, 6, 8, 12 or 20 (listing: Number of sides \"n\" must = 4, 6, 8, 12, or 20.)",
            ));
        }
    };
    let y = 2.0 * (PI / 5.0).cos();
    let z = 2.0 * (PI / 5.0).sin();
    let ri = [
        1.0 / 24.0_f64.sqrt(),
        0.5,
        1.0 / 6.0_f64.sqrt(),
        pow(y, 2.0) / (2.0 * z),
        pow(y, 2.0) / (2.0 * 3.0_f64.sqrt()),
    ]
    .map(|v| 1.0 * v);
    let s3 = 3.0_f64.sqrt() / 6.0;
    let rfi = [s3, 0.5, s3, 1.0 / z, s3].map(|v| 1.0 * v);
    let rfs_elementwise = [3.0, 4.0, 3.0, 5.0, 3.0].map(|k: f64| 1.0 / (2.0 * (PI / k).sin()));
    Ok(PolyhedronBranch {
        nn,
        ri,
        rfi,
        rfs_elementwise,
    })
}

/// Time series of a listing, one entry per sample of `t` (N x 1 columns in the listing).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ListingSeries {
    /// `t`, in s.
    pub t: Vec<f64>,
    /// `mef`: minus the moment about the front edge, in N m (listing units); > 0 tips forward.
    pub mef: Vec<f64>,
    /// `meb`: the moment about the back edge, in N m; > 0 tips backward.
    pub meb: Vec<f64>,
    /// `mu_needed = F_side ./ -F_up` (with the `F_up` the listing divides by).
    pub mu_needed: Vec<f64>,
    /// `F_side = |ff_x + fm_x|`, in N.
    pub f_side: Vec<f64>,
    /// `F_up = ff_y + fm_y` unclipped, in N (minus the normal force).
    pub f_up: Vec<f64>,
    /// Eq. 10a applied to `F_up` (the single-value listing's unused `F_up2`;
    /// `rolling_check_general`'s overwritten `F_up`).
    pub f_up_clipped: Vec<f64>,
    /// Whether `mu_needed` divides by `f_up_clipped` (`rolling_check_general`) or by `f_up`
    /// (single value, quirk 3).
    pub mu_uses_clipped: bool,
}

impl ListingSeries {
    /// The vertical force `mu_needed` was computed from (see `mu_uses_clipped`).
    pub fn f_up_used(&self) -> &[f64] {
        if self.mu_uses_clipped {
            &self.f_up_clipped
        } else {
            &self.f_up
        }
    }
}

/// Everything the single-value listing prints, its intermediates and its time series.
#[derive(Debug, Clone, PartialEq)]
pub struct SingleValueReport {
    /// `max(mef)`, printed "forward moment max", in N m.
    pub forward_moment_max: f64,
    /// `max(meb)`, printed "backward moment max", in N m.
    pub backward_moment_max: f64,
    /// Eq. 9, `(maxf - (maxb+|maxb|)/2)/ampf`.
    pub tip_check: f64,
    /// `max(mu_needed)`.
    pub max_mu_needed: f64,
    /// Eq. 10b, `mu - max(mu_needed)`.
    pub friction_check: f64,
    /// `work = |tip*fric| * (both > 0 ? 1 : -1)`.
    pub work: f64,
    /// `deltaEm = 2*(Ek(start_tip) - min(Ek))`, in J; one entry per `start_tip` index.
    pub delta_em: Vec<f64>,
    /// `deltaEf = mf*9.81*(ro-ri)`, in J (mixed units, quirk 10).
    pub delta_ef: f64,
    /// `if deltaEm > deltaEf` (all entries, and false if empty): `E_check == 'works'`.
    pub energy_check_works: bool,
    /// The geometry used (`ef`, `eb`, `ri`).
    pub geometry: ListingGeometry,
    /// `ro = sqrt(ri^2 + (l/2)^2)`.
    pub ro: f64,
    /// `po` after `po = po*ri - g/omega^2` (absolute, includes the sag).
    pub po: [f64; 3],
    /// `pod = |po_xy|`.
    pub pod: f64,
    /// `r1` after scaling (absolute).
    pub r1: f64,
    /// `r2` after scaling (absolute).
    pub r2: f64,
    /// `k = mm*omega^2`, in N/m (computed, unused by the listing).
    pub k: f64,
    /// `F_up_max = -(mm+mf)*9.81*01`, in N.
    pub f_up_max: f64,
    /// `max(mef)`.
    pub maxf: f64,
    /// `min(mef)`.
    pub minf: f64,
    /// `max(meb)`.
    pub maxb: f64,
    /// `ampf = (maxf - min(mef))/2`.
    pub ampf: f64,
    /// `start_tip` as 0-based sample indices (MATLAB's `find` minus 1); may hold ties.
    pub start_tip: Vec<usize>,
    /// `min(pt_tipping)`.
    pub pt_tipping_min: f64,
    /// `Ek(start_tip)`, in J.
    pub ek_at_start_tip: Vec<f64>,
    /// `min(Ek)`, in J.
    pub ek_min: f64,
    /// The time series (`mu_needed` from the unclipped `F_up`).
    pub series: ListingSeries,
}

impl SingleValueReport {
    /// The listing's `E_check` string.
    pub fn e_check(&self) -> &'static str {
        if self.energy_check_works {
            "works"
        } else {
            "does not work"
        }
    }

    /// What the listing's `fprintf` lines print.
    ///
    /// Byte-identical to Octave when `start_tip` is a single index (the report's case). When it
    /// is a vector or empty, Octave recycles the last template and prints `E_check` as
    /// character codes (fixtures README quirk 12, `Q5`); that is not mimicked: the energy line
    /// then lists every `deltaEm` in brackets.
    pub fn listing_stdout(&self) -> String {
        let mut s = String::new();
        s += &format!(
            "forward moment max = {}\n",
            c_fixed(self.forward_moment_max, 6, 4)
        );
        s += &format!(
            "backward moment max = {}\n",
            c_fixed(self.backward_moment_max, 6, 4)
        );
        s += &format!("tip check {}\n", c_fixed(self.tip_check, 6, 4));
        s += &format!("max mu needed = {}\n", c_fixed(self.max_mu_needed, 6, 4));
        s += &format!("friction check {}\n", c_fixed(self.friction_check, 6, 4));
        s += &format!("work = {}\n", c_fixed(self.work, 6, 4));
        let dem = match self.delta_em.as_slice() {
            [one] => c_fixed(*one, 0, 6),
            many => format!(
                "[{}]",
                many.iter()
                    .map(|v| c_fixed(*v, 0, 6))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        s += &format!(
            "Energy check: dEm = {}J, dEf = {}J, {}\n",
            dem,
            c_fixed(self.delta_ef, 0, 6),
            self.e_check()
        );
        s
    }
}

/// `%W.Pf` as Octave prints it (NaN and Inf spelled `NaN`, `Inf`, `-Inf`).
fn c_fixed(v: f64, width: usize, precision: usize) -> String {
    let body = if v.is_nan() {
        "NaN".to_string()
    } else if v.is_infinite() {
        if v > 0.0 { "Inf" } else { "-Inf" }.to_string()
    } else {
        format!("{v:.precision$}")
    };
    format!("{body:>width$}")
}

/// The kinematics and forces both listings compute in the same words (`pn` .. `F_up`).
struct ListingForces {
    p: Vec<[f64; 3]>,
    ff: Vec<[f64; 3]>,
    fm: Vec<[f64; 3]>,
    mef: Vec<f64>,
    meb: Vec<f64>,
    f_side: Vec<f64>,
    f_up: Vec<f64>,
}

/// The drive and masses the shared block reads (absolute `po`, `r1`, `r2`).
struct ListingDrive {
    po: [f64; 3],
    r1: f64,
    r2: f64,
    phi: f64,
    omega: f64,
    mf: f64,
    mm: f64,
}

/// One time sample of the block from `pn = [...]` to `F_up = ff(:,2)+fm(:,2)`, identical in
/// both listings:
///
/// ```text
/// pn = [r1*cos(w t)*cos(phi) - r2*sin(w t)*sin(phi), r1*cos(w t)*sin(phi) + r2*sin(w t)*cos(phi), 0]
/// p = po + pn;  a = -omega^2*pn;  ff = -g*mf;  fm = -(g+a)*mm;
/// mef = -cross(-ef,ff) - cross(p-ef,fm);  meb = cross(-eb,ff) + cross(p-eb,fm)   (z components)
/// F_side = |ff_x + fm_x|;  F_up = ff_y + fm_y
/// ```
///
/// Each sample is computed with the listing's operations in its order, so a row of
/// [`listing_forces`]'s arrays and [`general_fitness`]'s single pass give the same doubles.
/// `cross` is row-wise here; [`listing_forces`] applies quirk 13 for exactly 3 samples.
struct ListingKernel {
    drive: ListingDrive,
    cphi: f64,
    sphi: f64,
    minus_w2: f64,
    ff: [f64; 3],
    ef: [f64; 3],
    eb: [f64; 3],
    /// `cross(-ef, ff)` and `cross(-eb, ff)`: the same in every row.
    c1f: [f64; 3],
    c1b: [f64; 3],
}

/// One row of the block: `p`, `fm`, the two moments, `F_side`, `F_up`.
struct ListingSample {
    p: [f64; 3],
    fm: [f64; 3],
    mef: f64,
    meb: f64,
    f_side: f64,
    f_up: f64,
}

impl ListingKernel {
    fn new(geometry: &ListingGeometry, drive: ListingDrive) -> Self {
        let ff = G_LISTING.map(|gi| -gi * drive.mf);
        let minus_ef = geometry.ef.map(|e| -e);
        let minus_eb = geometry.eb.map(|e| -e);
        Self {
            cphi: drive.phi.cos(),
            sphi: drive.phi.sin(),
            minus_w2: -pow(drive.omega, 2.0),
            ff,
            ef: geometry.ef,
            eb: geometry.eb,
            c1f: cross3(minus_ef, ff),
            c1b: cross3(minus_eb, ff),
            drive,
        }
    }

    #[inline]
    fn sample(&self, ti: f64) -> ListingSample {
        let w = self.drive.omega;
        self.sample_at((w * ti).cos(), (w * ti).sin())
    }

    /// The row at `c = cos(omega t)`, `s = sin(omega t)`.
    #[inline]
    fn sample_at(&self, c: f64, s: f64) -> ListingSample {
        let d = &self.drive;
        let pn = [
            d.r1 * c * self.cphi - d.r2 * s * self.sphi,
            d.r1 * c * self.sphi + d.r2 * s * self.cphi,
            0.0,
        ];
        let p = add(d.po, pn);
        let a = pn.map(|qi| self.minus_w2 * qi);
        let fm = add(G_LISTING, a).map(|s| -s * d.mm);
        let c2f = cross3(sub(p, self.ef), fm);
        let c2b = cross3(sub(p, self.eb), fm);
        ListingSample {
            p,
            fm,
            mef: -self.c1f[2] - c2f[2],
            meb: self.c1b[2] + c2b[2],
            f_side: (self.ff[0] + fm[0]).abs(),
            f_up: self.ff[1] + fm[1],
        }
    }
}

/// The block over the whole time grid, as the listings' column arrays.
/// Eq. 10a as written applied to every sample's F_up (`F_up2`), and the friction needed
/// `mu_needed = F_side ./ -F_up`, divided by the clipped `F_up2` (`over_clipped`, as
/// `rolling_check_general` does) or by the unclipped `F_up` (as the single-value listing does).
fn clip_and_mu_needed(
    forces: &ListingForces,
    f_up_max: f64,
    over_clipped: bool,
) -> (Vec<f64>, Vec<f64>) {
    let clipped: Vec<f64> = forces
        .f_up
        .iter()
        .map(|&f| eq10a_as_written(f, f_up_max))
        .collect();
    let divisor = if over_clipped { &clipped } else { &forces.f_up };
    let mu_needed = forces
        .f_side
        .iter()
        .zip(divisor)
        .map(|(s, u)| s / -u)
        .collect();
    (clipped, mu_needed)
}

fn listing_forces(t: &[f64], geometry: &ListingGeometry, d: ListingDrive) -> ListingForces {
    let kernel = ListingKernel::new(geometry, d);
    let n = t.len();
    let mut f = ListingForces {
        p: Vec::with_capacity(n),
        ff: vec![kernel.ff; n],
        fm: Vec::with_capacity(n),
        mef: Vec::with_capacity(n),
        meb: Vec::with_capacity(n),
        f_side: Vec::with_capacity(n),
        f_up: Vec::with_capacity(n),
    };
    for &ti in t {
        let s = kernel.sample(ti);
        f.p.push(s.p);
        f.fm.push(s.fm);
        f.mef.push(s.mef);
        f.meb.push(s.meb);
        f.f_side.push(s.f_side);
        f.f_up.push(s.f_up);
    }
    if n == 3 {
        // Quirk 13: with exactly 3 rows `cross` runs down the columns.
        let rows = |v: [f64; 3]| vec![v; n];
        let p_ef: Vec<[f64; 3]> = f.p.iter().map(|pi| sub(*pi, geometry.ef)).collect();
        let p_eb: Vec<[f64; 3]> = f.p.iter().map(|pi| sub(*pi, geometry.eb)).collect();
        let c1f = cross_listing(&rows(geometry.ef.map(|e| -e)), &f.ff);
        let c2f = cross_listing(&p_ef, &f.fm);
        let c1b = cross_listing(&rows(geometry.eb.map(|e| -e)), &f.ff);
        let c2b = cross_listing(&p_eb, &f.fm);
        f.mef = c1f.iter().zip(&c2f).map(|(x, y)| -x[2] - y[2]).collect();
        f.meb = c1b.iter().zip(&c2b).map(|(x, y)| x[2] + y[2]).collect();
    }
    f
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Eq. 10a exactly as written, element-wise:
/// `F_up.*(F_up<F_up_max) + (F_up>F_up_max).*F_up_max.*exp((F_up_max-F_up)/10)`.
///
/// `exp` is the costliest call of the fitness and its value matters only where `above` is 1 or
/// where it is not finite (`0 * Inf` is NaN, quirk 2). Elsewhere `0 * F_up_max * e` is the same
/// signed zero for every finite `e > 0`, so `e = 1` stands in: the same double, without the call.
#[inline]
fn eq10a_as_written(f_up: f64, f_up_max: f64) -> f64 {
    let below = f64::from(u8::from(f_up < f_up_max));
    let above = f64::from(u8::from(f_up > f_up_max));
    let x = (f_up_max - f_up) / 10.0;
    // exp(x) is finite for x <= 700 (overflow starts at 709.78); NaN fails the test.
    let e = if above == 0.0 && x <= 700.0 {
        1.0
    } else {
        x.exp()
    };
    f_up * below + above * f_up_max * e
}

/// The results block shared by both listings: `maxf`, `maxb`, `ampf`, Eq. 9, Eq. 10b, `work`.
struct ListingChecks {
    maxf: f64,
    minf: f64,
    maxb: f64,
    ampf: f64,
    max_mu_needed: f64,
    tip_check: f64,
    friction_check: f64,
    work: f64,
}

fn listing_checks(mef: &[f64], meb: &[f64], mu_needed: &[f64], mu: f64) -> ListingChecks {
    let (mut f, mut b, mut m) = (SkipNan::new(), SkipNan::new(), SkipNan::new());
    mef.iter().for_each(|&v| f.push(v));
    meb.iter().for_each(|&v| b.push(v));
    mu_needed.iter().for_each(|&v| m.push(v));
    checks_from_extremes(f, b, m.max, mu)
}

/// The results block from the columns' extremes: `mef`'s max and min, `meb`'s max, and
/// `max(mu_needed)`.
fn checks_from_extremes(mef: SkipNan, meb: SkipNan, max_mu_needed: f64, mu: f64) -> ListingChecks {
    let (maxf, minf, maxb) = (mef.max, mef.min, meb.max);
    let ampf = (maxf - minf) / 2.0;
    let tip_check = (maxf - (maxb + maxb.abs()) / 2.0) / ampf;
    let friction_check = mu - max_mu_needed;
    let both = f64::from(u8::from(tip_check > 0.0 && friction_check > 0.0));
    let work = (tip_check * friction_check).abs() * (both * 2.0 - 1.0);
    ListingChecks {
        maxf,
        minf,
        maxb,
        ampf,
        max_mu_needed,
        tip_check,
        friction_check,
        work,
    }
}

/// The listings' time grid `(0:1/(tsnum*omega):2*pi/omega)'` as (increment, limit), validated.
fn listing_time_steps(tsnum: f64, omega: f64) -> Result<(f64, f64), ModelError> {
    check_positive("omega", omega, "rad/s")?;
    check_positive("tsnum", tsnum, "steps/rad")?;
    let samples = (2.0 * PI * tsnum).floor() + 1.0;
    if samples > MAX_SAMPLES as f64 {
        return Err(ModelError::range(
            "tsnum",
            tsnum,
            format!("(0, {}] steps/rad", (MAX_SAMPLES - 1) as f64 / (2.0 * PI)),
        ));
    }
    Ok((1.0 / (tsnum * omega), 2.0 * PI / omega))
}

/// The listings' time grid as a column.
fn listing_time_grid(tsnum: f64, omega: f64) -> Result<Vec<f64>, ModelError> {
    let (inc, limit) = listing_time_steps(tsnum, omega)?;
    Ok(colon_elements(inc, limit).collect())
}

/// Runs the single-value listing ("Matlab Code for Single Value test").
///
/// Errors: `omega` or `tsnum` not finite and positive (the port would not get a time grid);
/// for [`SolidKind::Polyhedron`], the listing's own `n` error or the error at which Octave
/// stops it ([`POLYHEDRON_LISTING_ERROR`]; see [`polyhedron_branch`] and
/// [`single_value_with_geometry`]). Everything else runs as in Octave, NaN and Inf included.
pub fn single_value(inputs: &SingleValueInputs) -> Result<SingleValueReport, ModelError> {
    let geometry = match inputs.kind {
        SolidKind::Prism => ListingGeometry::prism(inputs.n),
        SolidKind::Polyhedron => {
            polyhedron_branch(inputs.n)?;
            return Err(ModelError::Inconsistent(
                POLYHEDRON_LISTING_ERROR.to_string(),
            ));
        }
    };
    single_value_with_geometry(inputs, &geometry)
}

/// The single-value listing after its geometry block, for a given `ef`, `eb`, `ri`
/// (`inputs.kind` and `inputs.n` are not used). With [`ListingGeometry::prism`] this is
/// [`single_value`].
pub fn single_value_with_geometry(
    inputs: &SingleValueInputs,
    geometry: &ListingGeometry,
) -> Result<SingleValueReport, ModelError> {
    // t = (0:1/(tsnum*omega):2*pi/omega)'
    let t = listing_time_grid(inputs.tsnum, inputs.omega)?;
    let (mf, mm, omega, phi) = (inputs.mf, inputs.mm, inputs.omega, inputs.phi);
    let g = G_LISTING;
    let ri = geometry.ri;
    // ro = sqrt(ri^2+(l/2)^2);  po = po*ri-g/omega^2;  pod = ...;  r = r*(ri-rm-pod)
    let ro = (pow(ri, 2.0) + pow(inputs.l / 2.0, 2.0)).sqrt();
    let w2 = pow(omega, 2.0);
    let po = [0, 1, 2].map(|j| inputs.po[j] * ri - g[j] / w2);
    let pod = (pow(po[0], 2.0) + pow(po[1], 2.0)).sqrt();
    let r1 = inputs.r1 * (ri - inputs.rm - pod);
    let r2 = inputs.r2 * (ri - inputs.rm - pod);
    let drive = ListingDrive {
        po,
        r1,
        r2,
        phi,
        omega,
        mf,
        mm,
    };
    let forces = listing_forces(&t, geometry, drive);
    // F_up_max = -(mm+mf)*g(1,2)*01;  F_up2 = <Eq. 10a>;  mu_needed = F_side./-F_up
    let f_up_max = -(mm + mf) * g[1] * 1.0;
    // Quirk 3: the single-value listing divides by the unclipped F_up.
    let (f_up_clipped, mu_needed) = clip_and_mu_needed(&forces, f_up_max, false);

    // %% Energy methods and equilibrium point
    let n = t.len();
    let mut pt_tipping = Vec::with_capacity(n);
    for i in 0..n {
        let (fm, ff, p) = (forces.fm[i], forces.ff[i], forces.p[i]);
        let f = add(fm, ff);
        let pf = p[1] - fm[1] / fm[0] * p[0];
        let pt_x = -f[0] / f[1] * (pf - geometry.ef[1]);
        pt_tipping.push(f64::from(u8::from(pt_x > 1.0 / 2.0)) * (pt_x - 10.0));
    }
    let start_tip = find_min_ties(&pt_tipping);
    let half_mm = 1.0 / 2.0 * mm;
    let ek: Vec<f64> = t
        .iter()
        .map(|&ti| {
            let (c, s) = ((omega * ti).cos(), (omega * ti).sin());
            let v = [
                omega * (r1 * -s * phi.cos() - r2 * c * phi.sin()),
                omega * (-r1 * s * phi.sin() + r2 * c * phi.cos()),
                omega * 0.0,
            ];
            // sum(1/2*mm*v.^2, 2): v.^2 on a matrix is v.*v; the sum runs left to right.
            0.0 + half_mm * (v[0] * v[0]) + half_mm * (v[1] * v[1]) + half_mm * (v[2] * v[2])
        })
        .collect();
    let k = mm * w2;
    let ek_min = min_skip_nan(&ek);
    let ek_at_start_tip: Vec<f64> = start_tip.iter().map(|&i| ek[i]).collect();
    let delta_em: Vec<f64> = ek_at_start_tip.iter().map(|e| 2.0 * (e - ek_min)).collect();
    let delta_ef = mf * 9.81 * (ro - ri);
    let energy_check_works = if_all(delta_em.iter().map(|&e| e > delta_ef));

    // %% Results
    let checks = listing_checks(&forces.mef, &forces.meb, &mu_needed, inputs.mu);
    Ok(SingleValueReport {
        forward_moment_max: checks.maxf,
        backward_moment_max: checks.maxb,
        tip_check: checks.tip_check,
        max_mu_needed: checks.max_mu_needed,
        friction_check: checks.friction_check,
        work: checks.work,
        delta_em,
        delta_ef,
        energy_check_works,
        geometry: *geometry,
        ro,
        po,
        pod,
        r1,
        r2,
        k,
        f_up_max,
        maxf: checks.maxf,
        minf: checks.minf,
        maxb: checks.maxb,
        ampf: checks.ampf,
        start_tip,
        pt_tipping_min: min_skip_nan(&pt_tipping),
        ek_at_start_tip,
        ek_min,
        series: ListingSeries {
            t,
            mef: forces.mef,
            meb: forces.meb,
            mu_needed,
            f_side: forces.f_side,
            f_up: forces.f_up,
            f_up_clipped,
            mu_uses_clipped: false,
        },
    })
}

/// The genes' names, in the order of `rolling_check_general`'s arguments (and of the GA).
pub const GENE_NAMES: [&str; 12] = [
    "mfin", "mmin", "poxin", "poyin", "lin", "nin", "r1in", "r2in", "rmin", "muin", "phiin",
    "omegain",
];

/// `find_vars`' parameter ranges `[first, last]` in gene order (a scalar range is
/// `[x, x]`: the gene has no effect). Units: kg, kg, -, -, m, -, -, -, unit-edge, -, rad, rad/s.
pub const FIND_VARS_RANGES: [[f64; 2]; 12] = [
    [0.7, 0.74],
    [1.0, 1.0],
    [0.08, 0.085],
    [0.026, 0.037],
    [0.25, 0.25],
    [8.0, 8.0],
    [0.33, 0.43],
    [0.0, 0.04],
    [0.36, 0.38],
    [0.7, 0.7],
    [0.12, 0.16],
    [11.5, 13.0],
];

/// Everything `find_vars` computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FindVars {
    /// `mf`, in kg.
    pub mf: f64,
    /// `mm`, in kg (always 1).
    pub mm: f64,
    /// `pox`, relative, before the `po` transform.
    pub pox: f64,
    /// `poy`, relative, before the `po` transform.
    pub poy: f64,
    /// `l`, in m (always 0.25; used only in the idealness).
    pub l: f64,
    /// `n = ceil(...)` (always 8).
    pub n: f64,
    /// `r1` interpolated, relative (before scaling).
    pub r1_frac: f64,
    /// `r2` interpolated, relative.
    pub r2_frac: f64,
    /// `rm`, unit-edge length.
    pub rm: f64,
    /// `mu` (always 0.7).
    pub mu: f64,
    /// `phi`, in rad.
    pub phi: f64,
    /// `omega`, in rad/s.
    pub omega: f64,
    /// `g = [0, 9.81, 0]`.
    pub g: [f64; 3],
    /// `ri = 1/(2*tan(pi/n))` (unit edge).
    pub ri: f64,
    /// `po = [pox,poy,0].*(ri-rm-g./omega^2) - g./omega^2` (absolute, includes the sag).
    pub po: [f64; 3],
    /// `pod = |po_xy|`.
    pub pod: f64,
    /// `r = [r1,r2]*(ri-rm-pod)`, then `if r<0, r = [0,0]` (absolute).
    pub r: [f64; 2],
    /// The returned `idealness = 0 - sum` (negated Eq. 8).
    pub idealness: f64,
    /// The 12 Eq. 8 terms (`mfid` .. `omegaid` after their update).
    pub idealness_terms: [f64; 12],
}

/// Listing 3b, `find_vars`: genes (any reals; the GA keeps them in [0, 1]) to parameters.
///
/// Each parameter is `x(1) + (x(end) - x(1)) * gene` over [`FIND_VARS_RANGES`]; `n` is
/// `ceil`ed; Eq. 8 uses the relative `pox`, `poy`, `r1`, `r2`; then
/// `ri = 1/(2 tan(pi/n))`, `po` (quirk 7), `pod`, `r = [r1, r2] (ri - rm - pod)` and
/// `if r<0, r = [0,0]` (all elements, quirk 9).
pub fn find_vars(genes: &[f64; 12]) -> FindVars {
    let lerp = |k: usize| {
        let [first, last] = FIND_VARS_RANGES[k];
        first + (last - first) * genes[k]
    };
    let mf = lerp(0);
    let mm = lerp(1);
    let pox = lerp(2);
    let poy = lerp(3);
    let l = lerp(4);
    let n = lerp(5).ceil();
    let r1_frac = lerp(6);
    let r2_frac = lerp(7);
    let rm = lerp(8);
    let mu = lerp(9);
    let phi = lerp(10);
    let omega = lerp(11);
    let g = G_LISTING;
    let params = IdealnessParams {
        mf,
        mm,
        pox,
        poy,
        l,
        n,
        r1: r1_frac,
        r2: r2_frac,
        rm,
        mu,
        phi,
        omega,
    };
    let idealness_terms = idealness::idealness_terms(&params);
    let sum = idealness_terms.iter().fold(0.0, |s, t| s + t);
    let ideal = 0.0 - sum;
    // %% more calcs
    let ri = 1.0 / (2.0 * (PI / n).tan());
    let w2 = pow(omega, 2.0);
    let g_w2 = g.map(|gi| gi / w2);
    let rel = [pox, poy, 0.0];
    let po = [0, 1, 2].map(|j| rel[j] * (ri - rm - g_w2[j]) - g_w2[j]);
    let pod = (pow(po[0], 2.0) + pow(po[1], 2.0)).sqrt();
    let scale = ri - rm - pod;
    let mut r = [r1_frac * scale, r2_frac * scale];
    if if_all(r.map(|ri| ri < 0.0)) {
        r = [0.0, 0.0];
    }
    FindVars {
        mf,
        mm,
        pox,
        poy,
        l,
        n,
        r1_frac,
        r2_frac,
        rm,
        mu,
        phi,
        omega,
        g,
        ri,
        po,
        pod,
        r,
        idealness: ideal,
        idealness_terms,
    }
}

/// The results of `rolling_check_general` (its three outputs and the variables behind them).
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralReport {
    /// `work`: the continuous rolling measure (`|tip*fric|`, negative unless both > 0).
    pub work: f64,
    /// `idealness = find_vars' (negated) idealness / 160` (<= 0).
    pub idealness: f64,
    /// `fitness = work + idealness`.
    pub fitness: f64,
    /// Eq. 9.
    pub tip_check: f64,
    /// Eq. 10b, `mu - max(mu_needed)`.
    pub friction_check: f64,
    /// `max(mu_needed)` (the listing overwrites `mu_needed` with it).
    pub mu_needed_max: f64,
    /// `max(mef)`, in N m.
    pub maxf: f64,
    /// `min(mef)`, in N m.
    pub minf: f64,
    /// `max(meb)`, in N m.
    pub maxb: f64,
    /// `ampf = (maxf - min(mef))/2`, in N m.
    pub ampf: f64,
    /// `F_up_max = -(mm+mf)*9.81*0.01`, in N.
    pub f_up_max: f64,
    /// `ef` (front edge, unit edge) as used.
    pub geometry: ListingGeometry,
    /// Everything `find_vars` returned.
    pub vars: FindVars,
    /// The time series (`mu_needed` from the clipped `F_up`; `tsnum = 100`).
    pub series: ListingSeries,
}

/// Every gene finite (the listing would run on with NaN; the port refuses it, naming the gene).
fn check_finite_genes(genes: &[f64; 12]) -> Result<(), ModelError> {
    for (name, gene) in GENE_NAMES.iter().zip(genes) {
        if !gene.is_finite() {
            return Err(ModelError::range(
                *name,
                gene,
                "finite (the GA uses [0, 1])",
            ));
        }
    }
    Ok(())
}

/// `rolling_check_general`'s fixed time steps per radian.
pub const GENERAL_TSNUM: f64 = 100.0;

/// Listing 3a, `rolling_check_general`: the GA's fitness of one genome (gene order
/// [`GENE_NAMES`]).
///
/// Errors only if a gene is not finite, or the genes give `omega <= 0` (no time grid).
pub fn rolling_check_general(genes: &[f64; 12]) -> Result<GeneralReport, ModelError> {
    check_finite_genes(genes)?;
    let vars = find_vars(genes);
    let geometry = ListingGeometry::prism(vars.n);
    let t = listing_time_grid(GENERAL_TSNUM, vars.omega)?;
    let drive = general_drive(&vars);
    let forces = listing_forces(&t, &geometry, drive);
    let f_up_max = -(vars.mm + vars.mf) * vars.g[1] * 0.01;
    let (f_up_clipped, mu_needed) = clip_and_mu_needed(&forces, f_up_max, true);
    let checks = listing_checks(&forces.mef, &forces.meb, &mu_needed, vars.mu);
    let idealness = vars.idealness / idealness::IDEALNESS_SCALE;
    let fitness = checks.work + idealness;
    Ok(GeneralReport {
        work: checks.work,
        idealness,
        fitness,
        tip_check: checks.tip_check,
        friction_check: checks.friction_check,
        mu_needed_max: checks.max_mu_needed,
        maxf: checks.maxf,
        minf: checks.minf,
        maxb: checks.maxb,
        ampf: checks.ampf,
        f_up_max,
        geometry,
        vars,
        series: ListingSeries {
            t,
            mef: forces.mef,
            meb: forces.meb,
            mu_needed,
            f_side: forces.f_side,
            f_up: forces.f_up,
            f_up_clipped,
            mu_uses_clipped: true,
        },
    })
}

/// [`rolling_check_general`]'s `fitness` alone, in one pass over the time grid without
/// allocating: the same kernel, clip and extremes in the same order, so the same double
/// (`tests/regress_octave_fixtures.rs` and the tests below compare the bits). This is the
/// analytic objective's hot path: about 3x fewer cycles than building the report's series.
pub fn general_fitness(genes: &[f64; 12]) -> Result<f64, ModelError> {
    check_finite_genes(genes)?;
    let vars = find_vars(genes);
    let geometry = ListingGeometry::prism(vars.n);
    let (inc, limit) = listing_time_steps(GENERAL_TSNUM, vars.omega)?;
    let t = colon_elements(inc, limit);
    if t.len() == 3 {
        // Quirk 13 needs the arrays (not reachable with tsnum = 100; kept for exactness).
        return rolling_check_general(genes).map(|r| r.fitness);
    }
    let kernel = ListingKernel::new(&geometry, general_drive(&vars));
    let f_up_max = -(vars.mm + vars.mf) * vars.g[1] * 0.01;
    let (mut mef, mut meb, mut mu_needed) = (SkipNan::new(), SkipNan::new(), SkipNan::new());
    PHASES.with_borrow_mut(|phases| {
        for &(c, s) in phases.of(vars.omega, t) {
            let s = kernel.sample_at(c, s);
            mef.push(s.mef);
            meb.push_max(s.meb);
            mu_needed.push_max(s.f_side / -eq10a_as_written(s.f_up, f_up_max));
        }
    });
    let checks = checks_from_extremes(mef, meb, mu_needed.max, vars.mu);
    Ok(checks.work + vars.idealness / idealness::IDEALNESS_SCALE)
}

/// `(cos(omega t_i), sin(omega t_i))` over the time grid of the last `omega` seen on this
/// thread. The grid and the phases depend on `omega` alone, so an optimizer that varies the other
/// genes (grid4 enumerates `omega` as its slowest digit) skips the trigonometry, about a fifth of
/// the cost; any other caller pays one comparison. The values are the kernel's own `cos`/`sin`
/// of the same products, so the table changes no bit.
struct Phases {
    omega_bits: u64,
    phases: Vec<(f64, f64)>,
}

impl Phases {
    fn of(&mut self, omega: f64, t: impl Iterator<Item = f64>) -> &[(f64, f64)] {
        if self.omega_bits != omega.to_bits() || self.phases.is_empty() {
            self.phases.clear();
            self.phases
                .extend(t.map(|ti| ((omega * ti).cos(), (omega * ti).sin())));
            self.omega_bits = omega.to_bits();
        }
        &self.phases
    }
}

thread_local! {
    static PHASES: std::cell::RefCell<Phases> = const {
        std::cell::RefCell::new(Phases { omega_bits: 0, phases: Vec::new() })
    };
}

/// `rolling_check_general`'s drive: `find_vars`' absolute `po` and `r`.
fn general_drive(vars: &FindVars) -> ListingDrive {
    ListingDrive {
        po: vars.po,
        r1: vars.r[0],
        r2: vars.r[1],
        phi: vars.phi,
        omega: vars.omega,
        mf: vars.mf,
        mm: vars.mm,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `general_fitness` is `rolling_check_general(..).fitness` to the bit, over genomes inside
    /// the box, outside it (the listing accepts any reals) and at its corners.
    #[test]
    fn general_fitness_is_the_listing_fitness_bit_for_bit() {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut genomes = vec![[0.0; 12], [1.0; 12], [0.5; 12]];
        for k in 0..3000 {
            let spread = if k % 3 == 0 { 3.0 } else { 1.0 };
            genomes.push([0; 12].map(|_| spread * (next() - 0.5) + 0.5));
        }
        let mut nan = 0;
        for g in &genomes {
            match (rolling_check_general(g), general_fitness(g)) {
                (Ok(r), Ok(f)) => {
                    nan += usize::from(f.is_nan());
                    assert_eq!(f.to_bits(), r.fitness.to_bits(), "genes {g:?}");
                }
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                (a, b) => panic!("genes {g:?}: {a:?} vs {b:?}"),
            }
        }
        // The spread genomes reach omega <= 0 (errors) and clipped/degenerate cases.
        assert!(nan < genomes.len());
        assert!(general_fitness(&[f64::NAN; 12]).is_err());
    }

    #[test]
    fn eq10a_tie_gives_minus_zero() {
        let v = eq10a_as_written(-0.17, -0.17);
        assert_eq!(v, 0.0);
        assert!(v.is_sign_negative());
        assert_eq!(1.0 / -v, f64::INFINITY);
        assert!((0.0 / -v).is_nan());
        assert_eq!(eq10a_as_written(-1.0, -0.17), -1.0);
        assert!((eq10a_as_written(0.5, -0.17) - -0.158_983_184_227_252_02).abs() < 1e-15);
    }

    /// The skipped `exp` changes no bit: against the formula with the call, over ordinary,
    /// tied, overflowing, underflowing and non-finite inputs.
    #[test]
    fn eq10a_without_the_exp_call_is_the_formula() {
        let with_exp = |f_up: f64, f_up_max: f64| {
            let below = f64::from(u8::from(f_up < f_up_max));
            let above = f64::from(u8::from(f_up > f_up_max));
            f_up * below + above * f_up_max * ((f_up_max - f_up) / 10.0).exp()
        };
        let values = [
            0.0,
            -0.0,
            1e-300,
            -0.17,
            0.17,
            -1.0,
            5.0,
            -7000.0,
            -7097.8,
            -7200.0,
            7200.0,
            8000.0,
            -1e6,
            1e6,
            f64::INFINITY,
            -f64::INFINITY,
            f64::NAN,
            f64::MAX,
            -f64::MAX,
        ];
        for &a in &values {
            for &b in &values {
                let (x, y) = (eq10a_as_written(a, b), with_exp(a, b));
                assert!(
                    x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                    "eq10a({a:e}, {b:e}) = {x:e}, formula {y:e}"
                );
            }
        }
    }

    #[test]
    fn polyhedron_branch_stops_like_the_listing() {
        let err = single_value(&SingleValueInputs {
            kind: SolidKind::Polyhedron,
            n: 6.0,
            ..SingleValueInputs::report()
        })
        .unwrap_err();
        assert!(err.to_string().contains("nonconformant"), "{err}");
        let err = polyhedron_branch(5.0).unwrap_err();
        assert!(err.to_string().contains("4, 6, 8, 12"), "{err}");
        let b = polyhedron_branch(12.0).unwrap();
        assert_eq!(b.nn, 4);
        // rfi(4) is the pentagon's circumradius, not its inradius.
        assert!((b.rfi[3] - 1.0 / (2.0 * (PI / 5.0).sin())).abs() < 1e-15);
        let cube = polyhedron_branch(6.0).unwrap().repaired_geometry();
        assert_eq!(cube.ef, [0.5, -0.5, 0.0]);
        assert!((cube.eb[0] - 0.5_f64.sqrt()).abs() < 1e-15);
        // With the smallest repair the rest of the listing runs.
        let r = single_value_with_geometry(&SingleValueInputs::report(), &cube).unwrap();
        assert_eq!(r.series.t.len(), 63);
        assert!(r.tip_check.is_finite());
    }

    #[test]
    fn three_samples_make_cross_run_down_the_columns() {
        // tsnum = 0.4 gives floor(2 pi 0.4) + 1 = 3 samples: every moment is then 0 (quirk 13).
        let r = single_value(&SingleValueInputs {
            tsnum: 0.4,
            ..SingleValueInputs::report()
        })
        .unwrap();
        assert_eq!(r.series.t.len(), 3);
        assert!(r.series.mef.iter().all(|&m| m == 0.0));
    }
}
