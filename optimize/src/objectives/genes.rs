//! Genes of the robot objectives: each maps [0, 1] linearly onto one numeric configuration field
//! within bounds (`path=lo:hi`, e.g. `drive.omega=6:15`).

use crate::gene::GeneSpec;
use polyroll_model::Config;
use polyroll_model::config::MassValue;

/// The configuration fields a gene can set, with their units.
pub const GENE_PATHS: [(&str, &str); 15] = [
    ("drive.omega", "rad/s"),
    ("drive.r1", "m"),
    ("drive.r2", "m"),
    ("drive.phi", "rad"),
    ("drive.offset_x", "m"),
    ("drive.offset_z", "m"),
    ("drive.theta0", "rad"),
    ("drive.switch_phase", "rad"),
    ("mass.mass", "kg"),
    ("mass.radius", "m"),
    ("mass.damping", "N s/m"),
    ("mass.stiffness", "N/m"),
    ("frame.edge_length", "m"),
    ("frame.mass", "kg"),
    ("ground.friction", ""),
];

/// Per-servo genes: `mass.strings.trim_amplitude.K` (m) and `mass.strings.trim_phase.K` (rad)
/// set the trim of string K (1-based, string order) of `mass.strings.trims`: the string-length
/// schedule of one servo, beyond the ellipse's.
const TRIM_GENES: [(&str, &str, usize); 2] = [
    ("mass.strings.trim_amplitude.", "m", 0),
    ("mass.strings.trim_phase.", "rad", 1),
];

/// (string index from 0, 0 for the amplitude or 1 for the phase, unit) of a per-servo gene path.
fn trim_gene(path: &str) -> Option<(usize, usize, &'static str)> {
    TRIM_GENES.iter().find_map(|(prefix, unit, which)| {
        let k: usize = path.strip_prefix(prefix)?.parse().ok()?;
        (1..=64).contains(&k).then_some((k - 1, *which, *unit))
    })
}

/// One gene: a configuration field and its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigGene {
    /// The field, one of [`GENE_PATHS`].
    pub path: String,
    /// Lower bound, in the field's unit.
    pub lo: f64,
    /// Upper bound, in the field's unit.
    pub hi: f64,
}

impl ConfigGene {
    /// The gene as the optimizer's [`GeneSpec`].
    pub fn spec(&self) -> GeneSpec {
        let unit = GENE_PATHS
            .iter()
            .find(|(p, _)| *p == self.path)
            .map(|(_, u)| *u)
            .or_else(|| trim_gene(&self.path).map(|(_, _, u)| u))
            .unwrap_or("");
        GeneSpec::new(self.path.clone(), self.lo, self.hi, unit)
    }

    /// The field's value for gene g in [0, 1]: lo + (hi - lo) g, in the field's unit.
    pub fn value(&self, g: f64) -> f64 {
        self.lo + (self.hi - self.lo) * g
    }

    /// Writes `value` (in the field's unit) into `config`.
    pub fn apply(&self, config: &mut Config, value: f64) -> Result<(), String> {
        let need_drive = || format!("gene {} needs a [drive]", self.path);
        let need_mass = || format!("gene {} needs a [mass]", self.path);
        match self.path.as_str() {
            "drive.omega" => config.drive.as_mut().ok_or_else(need_drive)?.omega = value,
            "drive.r1" => config.drive.as_mut().ok_or_else(need_drive)?.r1 = value,
            "drive.r2" => config.drive.as_mut().ok_or_else(need_drive)?.r2 = value,
            "drive.phi" => config.drive.as_mut().ok_or_else(need_drive)?.phi = value,
            "drive.offset_x" => config.drive.as_mut().ok_or_else(need_drive)?.offset[0] = value,
            "drive.offset_z" => config.drive.as_mut().ok_or_else(need_drive)?.offset[1] = value,
            "drive.theta0" => config.drive.as_mut().ok_or_else(need_drive)?.theta0 = value,
            "drive.switch_phase" => {
                config.drive.as_mut().ok_or_else(need_drive)?.switch_phase = value
            }
            "mass.mass" => config.mass.as_mut().ok_or_else(need_mass)?.mass = value,
            "mass.radius" => config.mass.as_mut().ok_or_else(need_mass)?.radius = value,
            "mass.damping" => config.mass.as_mut().ok_or_else(need_mass)?.damping = value,
            "mass.stiffness" => config.mass.as_mut().ok_or_else(need_mass)?.stiffness = Some(value),
            "frame.edge_length" => config.frame.edge_length = value,
            "frame.mass" => config.frame.mass = MassValue::Kg(value),
            "ground.friction" => config.ground.friction = value,
            other => {
                let (k, which, _) =
                    trim_gene(other).ok_or_else(|| format!("unknown gene field {other}"))?;
                let strings = config
                    .mass
                    .as_mut()
                    .ok_or_else(need_mass)?
                    .strings
                    .as_mut()
                    .ok_or_else(|| format!("gene {other} needs [mass.strings]"))?;
                if strings.trims.len() <= k {
                    strings.trims.resize(k + 1, [0.0, 0.0]);
                }
                strings.trims[k][which] = value;
            }
        }
        Ok(())
    }
}

/// Parses `path=lo:hi[,path=lo:hi...]`; a field given twice is an error.
pub fn parse_genes(text: &str) -> Result<Vec<ConfigGene>, String> {
    let genes = parse_gene_list(text)?;
    for (i, g) in genes.iter().enumerate() {
        if genes[..i].iter().any(|h| h.path == g.path) {
            return Err(format!("--genes: {} is given twice", g.path));
        }
    }
    Ok(genes)
}

/// Checks that both bounds of every gene are allowed values of its field in `base` (the
/// configuration's own range check, so the message names the field and its range), and that a
/// robot builds from them.
pub fn check_genes(base: &Config, genes: &[ConfigGene]) -> Result<(), String> {
    for g in genes {
        for (which, v) in [("lo", g.lo), ("hi", g.hi)] {
            let mut c = base.clone();
            g.apply(&mut c, v)?;
            // The configuration's checks, then the robot's (a servo K beyond the design's
            // strings passes the first): every evaluation would fail the same way.
            let fails = |e: String| {
                format!(
                    "--genes {}={}:{}: its {which} bound fails: {e}",
                    g.path, g.lo, g.hi
                )
            };
            c.validate().map_err(|e| fails(e.to_string()))?;
            polyroll_model::Robot::build(&c).map_err(|e| fails(e.to_string()))?;
        }
    }
    Ok(())
}

fn parse_gene_list(text: &str) -> Result<Vec<ConfigGene>, String> {
    text.split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|item| {
            let (path, range) = item.split_once('=').ok_or_else(|| {
                format!("--genes {item:?}: expected path=lo:hi, e.g. drive.omega=6:15")
            })?;
            let path = path.trim();
            if !GENE_PATHS.iter().any(|(p, _)| *p == path) && trim_gene(path).is_none() {
                let known: Vec<&str> = GENE_PATHS.iter().map(|(p, _)| *p).collect();
                return Err(format!(
                    "--genes: unknown field {path:?}; allowed: {}, and per servo K (1..=64) \
                     mass.strings.trim_amplitude.K, mass.strings.trim_phase.K",
                    known.join(", ")
                ));
            }
            let (lo, hi) = range
                .split_once(':')
                .and_then(|(a, b)| Some((a.trim().parse().ok()?, b.trim().parse().ok()?)))
                .ok_or_else(|| format!("--genes {path}: bounds {range:?} are not lo:hi numbers"))?;
            if !(f64::is_finite(lo) && f64::is_finite(hi) && lo <= hi) {
                return Err(format!(
                    "--genes {path}: bounds [{lo}, {hi}] must be finite, lo <= hi"
                ));
            }
            Ok(ConfigGene {
                path: path.to_string(),
                lo,
                hi,
            })
        })
        .collect()
}

/// Default genes of the `prototype` objective: the drive, in the prototype's range (its 12
/// strings give 0.09 m of travel through Eq. 13, so the ellipse's radii stay within 0.04 m and
/// its centre within 0.03 m of the centroid; the strings' damper is left as configured).
pub fn default_prototype_genes() -> Vec<ConfigGene> {
    parse_genes(
        "drive.omega=4:15,drive.r1=0:0.04,drive.r2=-0.04:0.04,drive.phi=-0.8:0.8,\
         drive.offset_x=-0.03:0.03,drive.offset_z=-0.03:0.03",
    )
    .expect("valid default genes")
}

/// The genes of the robot objective `kind` (`sim`, `robust`, `prototype`): `spec` (`--genes`
/// text) parsed, or the kind's defaults.
pub fn genes_for(kind: &str, spec: Option<&str>) -> Result<Vec<ConfigGene>, String> {
    match spec {
        Some(text) => parse_genes(text),
        None if kind == "prototype" => Ok(default_prototype_genes()),
        None => Ok(default_sim_genes()),
    }
}

/// Default genes of the `sim` objective: the drive, and the suspension's damping.
pub fn default_sim_genes() -> Vec<ConfigGene> {
    parse_genes(
        "drive.omega=6:15,drive.r1=0:0.16,drive.r2=-0.08:0.08,drive.phi=-0.8:0.8,\
         drive.offset_x=-0.05:0.05,drive.offset_z=-0.05:0.05,mass.damping=0.5:10",
    )
    .expect("valid default genes")
}
