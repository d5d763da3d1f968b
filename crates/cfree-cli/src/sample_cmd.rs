//! `cfree sample`: the lecture's figures — random samples with their largest empty ball,
//! Halton and Hammersley points, the Voronoi diagram — and the numbers behind them.

use crate::render::{Color, Drawing, Style};
use crate::CliError;
use cfree::sample::quality::voronoi_edges_2d;
use cfree::sample::{discrepancy_l2_star, dispersion, AnySource, PointSource, SourceOptions};
use cfree::space::Norm;
use clap::Args;
use std::io::Write;

/// Largest n for which the O(n²) discrepancy is computed unless `--discrepancy` forces it.
const DISCREPANCY_AUTO_MAX: usize = 20_000;
/// Largest n accepted.
/// The largest index + 1 a quasi-random sequence is drawn to.
const MAX_INDEX: u64 = 1 << 32;
const MAX_N: u64 = 10_000_000;

#[derive(Args, Debug)]
pub struct SampleArgs {
    /// Point source: random, halton, hammersley or sobol.
    #[arg(long, default_value = "random")]
    sampler: String,
    /// Engine of the random sampler: lcg, minstd, mt19937, pcg64 or xoshiro256pp.
    #[arg(long, default_value = "pcg64")]
    rng: String,
    /// Number of points.
    #[arg(long, default_value_t = 1000)]
    n: u64,
    /// Dimension of the points.
    #[arg(long, default_value_t = 2)]
    dim: usize,
    /// Seed of the engine (and of the scramble).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// First index of a Halton or Sobol sequence (--start + --n at most 2^32).
    #[arg(long, default_value_t = 0)]
    start: u64,
    /// Scramble Halton (digit permutations) or Sobol (matrix scramble + digital shift).
    #[arg(long)]
    scramble: bool,
    /// Lower corner of the box, comma separated (default all 0).
    #[arg(long)]
    lower: Option<String>,
    /// Upper corner of the box, comma separated (default all 1).
    #[arg(long)]
    upper: Option<String>,
    /// Metric of the dispersion: l1, l2, linf, or a number p ≥ 1.
    #[arg(long, default_value = "l2")]
    metric: String,
    /// Write the points as CSV to FILE, or to standard output with '-'.
    #[arg(long, value_name = "FILE|-")]
    csv: Option<String>,
    /// Draw the point set (2D, or the first two coordinates) as SVG.
    #[arg(long, value_name = "FILE")]
    svg: Option<String>,
    /// Draw the point set as PNG.
    #[arg(long, value_name = "FILE")]
    png: Option<String>,
    /// Also draw the Voronoi diagram (2D).
    #[arg(long)]
    voronoi: bool,
    /// Compute the L2-star discrepancy even above 20,000 points (it costs O(n²)).
    #[arg(long)]
    discrepancy: bool,
}

fn parse_list(flag: &str, s: &str, dim: usize) -> Result<Vec<f64>, CliError> {
    let vals: Vec<&str> = s.split(',').map(str::trim).collect();
    let vals = if vals.len() == 1 && dim > 1 { vec![vals[0]; dim] } else { vals };
    if vals.len() != dim {
        return Err(CliError(format!("--{flag}: '{s}' has {} values, --dim is {dim}", vals.len())));
    }
    vals.iter()
        .map(|v| match v.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(CliError(format!("--{flag}: '{v}' is not a finite number"))),
        })
        .collect()
}

fn parse_metric(s: &str) -> Result<Norm, CliError> {
    let p = match s.to_ascii_lowercase().as_str() {
        "l1" => 1.0,
        "l2" => 2.0,
        "linf" | "inf" => f64::INFINITY,
        other => other
            .trim_start_matches('l')
            .parse::<f64>()
            .map_err(|_| CliError(format!("--metric: '{s}' is not l1, l2, linf or a number p ≥ 1")))?,
    };
    Norm::from_p(p).map_err(|e| CliError(format!("--metric: {e}")))
}

/// The largest `--dim` (far above every sequence's own limit; a larger one is refused before
/// the bounds are allocated).
const MAX_DIM: usize = 1 << 16;

pub fn run(a: SampleArgs) -> Result<(), CliError> {
    let csv = a.csv.as_deref().filter(|&p| p != "-");
    crate::render::check_outputs(&[
        ("--csv", csv),
        ("--svg", a.svg.as_deref()),
        ("--png", a.png.as_deref()),
    ])?;
    if a.n == 0 || a.n > MAX_N {
        return Err(CliError(format!("--n: {} is out of range (1 to {MAX_N})", a.n)));
    }
    if a.dim == 0 || a.dim > MAX_DIM {
        return Err(CliError(format!("--dim: {} is out of range (1 to {MAX_DIM})", a.dim)));
    }
    // Beyond 2^32 indices Halton's radical inverses round up to 1.0 (outside [0, 1)) and
    // Sobol's 32-bit direction numbers repeat; start + n also must not wrap around u64.
    if a.start.checked_add(a.n).is_none_or(|end| end > MAX_INDEX) {
        return Err(CliError(format!(
            "--start: {} is out of range (--start + --n must be at most 2^32 = {MAX_INDEX})",
            a.start
        )));
    }
    // Checked before anything is allocated: n · dim coordinates.
    cfree::sample::batch_len(a.n as usize, a.dim, "--n × --dim").map_err(|e| CliError(e.to_string()))?;
    let norm = parse_metric(&a.metric)?;
    let lower =
        a.lower.as_deref().map(|s| parse_list("lower", s, a.dim)).transpose()?.unwrap_or(vec![0.0; a.dim]);
    let upper =
        a.upper.as_deref().map(|s| parse_list("upper", s, a.dim)).transpose()?.unwrap_or(vec![1.0; a.dim]);
    if let Some(k) = (0..a.dim).find(|&k| lower[k] >= upper[k]) {
        return Err(CliError(format!(
            "--lower/--upper: coordinate {k} has lower {} ≥ upper {}",
            lower[k], upper[k]
        )));
    }
    let opts =
        SourceOptions { seed: a.seed, start: a.start, scramble: a.scramble, n: a.n, scramble_seed: None };
    let mut src = AnySource::new(&a.sampler, &a.rng, a.dim, opts).map_err(|e| {
        let flag = match &e {
            cfree::Error::UnknownName { what, .. } if what == "rng" => "--rng",
            cfree::Error::UnknownName { .. } => "--sampler",
            _ => "--dim",
        };
        CliError(format!("{flag}: {e}"))
    })?;
    let n = a.n as usize;
    let mut pts = vec![0.0; n * a.dim];
    let mut u = vec![0.0; a.dim];
    for p in pts.chunks_exact_mut(a.dim) {
        src.next_point(&mut u);
        for k in 0..a.dim {
            p[k] = lower[k] + u[k] * (upper[k] - lower[k]);
        }
    }

    let disp = dispersion(&pts, a.dim, &lower, &upper, norm)?;
    let disc = if n <= DISCREPANCY_AUTO_MAX || a.discrepancy {
        Some(discrepancy_l2_star(&pts, a.dim, &lower, &upper)?)
    } else {
        None
    };

    if let Some(path) = &a.csv {
        write_csv(path, &pts, a.dim)?;
    }
    let report = format!(
        "{} points of {} in {} dimensions\ndispersion ({}, {}): {:.6} (largest empty ball centred at {})\nL2-star discrepancy: {}",
        n,
        src.label(),
        a.dim,
        a.metric,
        if disp.exact { "exact" } else { "estimate, a lower bound" },
        disp.radius,
        fmt_point(&disp.center),
        match disc {
            Some(t) => format!("{t:.6}"),
            None => format!("skipped above {DISCREPANCY_AUTO_MAX} points (O(n²)); pass --discrepancy to compute it"),
        }
    );
    // With the points on standard output, the report goes to standard error.
    if a.csv.as_deref() == Some("-") {
        eprintln!("{report}");
    } else {
        println!("{report}");
    }

    if a.svg.is_some() || a.png.is_some() {
        let d = draw(&a, &pts, &lower, &upper, &disp, norm)?;
        if let Some(path) = &a.svg {
            std::fs::write(path, d.to_svg())
                .map_err(|e| CliError(format!("--svg: cannot write '{path}': {e}")))?;
        }
        if let Some(path) = &a.png {
            let png = d.to_png().map_err(|e| CliError(format!("--png: {e}")))?;
            std::fs::write(path, png).map_err(|e| CliError(format!("--png: cannot write '{path}': {e}")))?;
        }
    }
    Ok(())
}

fn fmt_point(p: &[f64]) -> String {
    let s: Vec<String> = p.iter().map(|x| format!("{x:.4}")).collect();
    format!("({})", s.join(", "))
}

fn write_csv(path: &str, pts: &[f64], dim: usize) -> Result<(), CliError> {
    let mut out = String::with_capacity(pts.len() * 20);
    let header: Vec<String> = (0..dim).map(|k| format!("x{k}")).collect();
    out.push_str(&header.join(","));
    out.push('\n');
    for p in pts.chunks_exact(dim) {
        let row: Vec<String> = p.iter().map(|x| x.to_string()).collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    if path == "-" {
        std::io::stdout()
            .write_all(out.as_bytes())
            .map_err(|e| CliError(format!("--csv: cannot write to standard output: {e}")))
    } else {
        std::fs::write(path, out).map_err(|e| CliError(format!("--csv: cannot write '{path}': {e}")))
    }
}

fn draw(
    a: &SampleArgs,
    pts: &[f64],
    lower: &[f64],
    upper: &[f64],
    disp: &cfree::sample::Dispersion,
    norm: Norm,
) -> Result<Drawing, CliError> {
    let dim = a.dim;
    let (lo, hi) = if dim >= 2 {
        ([lower[0], lower[1]], [upper[0], upper[1]])
    } else {
        ([lower[0], -0.05], [upper[0], 0.05])
    };
    let mut d = Drawing::new(lo, hi, 640);
    d.rect(lo, hi, Style::stroke(Color::BLACK, 1.0));
    if dim == 2 && a.voronoi {
        for e in voronoi_edges_2d(pts, lower, upper)? {
            d.line([e[0], e[1]], [e[2], e[3]], Style::stroke(Color::BLUE, 0.8));
        }
    }
    let r = if pts.len() / dim > 5000 { 1.2 } else { 2.2 };
    for p in pts.chunks_exact(dim) {
        let q = if dim >= 2 { [p[0], p[1]] } else { [p[0], 0.0] };
        d.dot(q, r, Style::fill(Color::BLACK));
    }
    if dim == 2 {
        let c = [disp.center[0], disp.center[1]];
        match norm {
            Norm::L2 => d.circle(c, disp.radius, Style::stroke(Color::RED, 2.0)),
            Norm::LInf => d.rect(
                [c[0] - disp.radius, c[1] - disp.radius],
                [c[0] + disp.radius, c[1] + disp.radius],
                Style::stroke(Color::RED, 2.0),
            ),
            Norm::L1 => d.polygon(
                vec![
                    [c[0] + disp.radius, c[1]],
                    [c[0], c[1] + disp.radius],
                    [c[0] - disp.radius, c[1]],
                    [c[0], c[1] - disp.radius],
                ],
                Style::stroke(Color::RED, 2.0),
            ),
            Norm::Lp(_) => d.circle(c, disp.radius, Style::stroke(Color::RED, 2.0)),
        }
        d.dot(c, 3.0, Style::fill(Color::RED));
    }
    d.text(
        [lo[0], hi[1]],
        format!("{} — {} points, dispersion {:.4}", a.sampler, pts.len() / dim, disp.radius),
    );
    Ok(d)
}
