//! `polyroll geometry`: a frame's geometry derived from its vertices (radii, volume, dihedral
//! angle, edge positions), beside the report's Table 1 and MATLAB values for the front edge.
//! Prints a table (quantity, value, unit, note) or, with `--json`, one JSON object.

use anyhow::anyhow;
use clap::Args;
use polyroll_model::ModelError;
use polyroll_model::frame::geometry_report::{Report, Row, Value, fmt_num, rows};
use polyroll_model::frame::{FrameGeometry, FrameShape};
use std::process::ExitCode;

/// Default number of prism sides n.
const DEFAULT_SIDES: i64 = 8;
/// Default prism length along its axis, in m.
const DEFAULT_PRISM_LENGTH: f64 = 0.3;

/// Arguments of `polyroll geometry`.
#[derive(Debug, Args)]
pub struct GeometryArgs {
    /// Frame shape: prism | tetrahedron | cube | octahedron | dodecahedron | icosahedron.
    #[arg(long, value_name = "SHAPE")]
    pub shape: String,
    /// Number of sides n of a prism's polygon, 3..=64 [default: 8]; prisms only.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub sides: Option<i64>,
    /// Edge length l, in m (a prism's polygon side); > 0.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.25,
        allow_negative_numbers = true
    )]
    pub edge: f64,
    /// Length of a prism along its axis (y), in m, > 0 [default: 0.3]; prisms only.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub length: Option<f64>,
    /// Print one JSON object (snake_case keys, units in the names) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(args: &GeometryArgs) -> anyhow::Result<ExitCode> {
    let shape = parse_shape(args).map_err(flag_error)?;
    let (lo, hi) = polyroll_model::config::EDGE_LENGTH_RANGE_M;
    if !(args.edge >= lo && args.edge <= hi) {
        return Err(flag_error(ModelError::range(
            "frame.edge_length",
            format!("{:?}", args.edge),
            format!("[{lo:e}, {hi}] m"),
        )));
    }
    let geometry = FrameGeometry::new(&shape, args.edge).map_err(flag_error)?;
    let report = rows(&geometry);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_table(&geometry, &report);
    }
    Ok(ExitCode::SUCCESS)
}

/// The shape from the flags, prism defaults filled in.
fn parse_shape(args: &GeometryArgs) -> Result<FrameShape, ModelError> {
    let prism = args.shape == "prism";
    let sides = match args.sides {
        Some(n) if !(0..=i64::from(u16::MAX)).contains(&n) => {
            return Err(ModelError::range("frame.sides", n, "[3, 64]"));
        }
        Some(n) => Some(n as usize),
        None if prism => Some(DEFAULT_SIDES as usize),
        None => None,
    };
    let length = args.length.or(prism.then_some(DEFAULT_PRISM_LENGTH));
    FrameShape::from_name(&args.shape, sides, length)
}

/// Prefixes a model error with the command-line flag it came from.
fn flag_error(e: ModelError) -> anyhow::Error {
    let flag = match &e {
        ModelError::OutOfRange { field, .. } => match field.as_str() {
            "frame.shape" => Some("--shape"),
            "frame.sides" => Some("--sides"),
            "frame.length" => Some("--length"),
            "frame.edge_length" => Some("--edge"),
            _ => None,
        },
        _ => None,
    };
    match flag {
        Some(f) => anyhow!("{f}: {e}"),
        None => anyhow!(e),
    }
}

fn print_table(g: &FrameGeometry, report: &Report) {
    println!(
        "{} frame, edge l = {} m: geometry derived from its vertices (rest pose: centroid at \
         the origin, bottom face down, front edge E toward +x)",
        g.shape(),
        g.edge_length()
    );
    let shown: Vec<&Row> = report.0.iter().filter(|r| r.table).collect();
    let text: Vec<String> = shown
        .iter()
        .map(|r| match &r.value {
            Value::Num(x) => fmt_num(*x),
            Value::Int(n) => n.to_string(),
            Value::Text(t) => t.clone(),
            Value::Bool(b) => b.to_string(),
        })
        .collect();
    let w_label = shown.iter().map(|r| r.label.len()).max().unwrap_or(0);
    let w_value = text.iter().map(|t| t.len()).max().unwrap_or(0);
    for (r, t) in shown.iter().zip(&text) {
        let line = format!(
            "  {:<w_label$}  {:>w_value$}  {:<4} {}",
            r.label, t, r.unit, r.note
        );
        println!("{}", line.trim_end());
    }
}
