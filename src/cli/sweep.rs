//! `gearnoise sweep`: steady-state studies over one- or two-parameter grids.
//! Formats and plots are documented in `docs/sweep.md`.

use std::path::{Path, PathBuf};

use clap::Args;

use super::analyze::MethodArg;
use super::progress::Progress;
use super::ConfigArgs;
use crate::analysis::{sweep_csv, sweep_json, Grid, SweepPoint};
use crate::config::{registry, ParamSet};
use crate::dynamics::lti::natural_frequencies;
use crate::dynamics::{GearSystem, Method};
use crate::error::Error;
use crate::plots::{campbell, heat_map, line_chart, waterfall, RpmSpectrum, Series};
use crate::tables::{check_destination, sweep_table, write_parquet, Provenance};
use anyhow::Result;
use gearnoise_commands::sweep as commands;

/// The speed parameter that adds a waterfall and a Campbell diagram.
const SPEED: &str = "operating.speed_rpm";

/// Most speed steps drawn in one waterfall (evenly spaced over the swept speeds).
const WATERFALL_STEPS: usize = 12;

/// Level offset between successive spectra of the waterfall, dB.
const WATERFALL_OFFSET_DB: f64 = 10.0;

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// A swept parameter: dotted.name=START:STOP:STEP (STOP inclusive); once
    /// or twice (2-D grid, the first varies slowest).
    #[arg(long = "over", value_name = "NAME=START:STOP:STEP", required = true)]
    over: Vec<String>,
    /// Print the JSON document instead of the table.
    #[arg(long)]
    json: bool,
    /// Write one CSV row per grid point and harmonic to FILE.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write the JSON document to FILE.
    #[arg(long = "out-json", value_name = "FILE")]
    out_json: Option<PathBuf>,
    /// Write one row per grid point and harmonic to FILE as Apache Parquet
    /// (docs/parquet.md).
    #[arg(long, value_name = "FILE")]
    parquet: Option<PathBuf>,
    /// Write SPL charts (SVG and PNG) into DIR.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Worker threads [default: the available parallelism].
    #[arg(long, value_name = "N")]
    jobs: Option<usize>,
    /// Steady-state method.
    #[arg(long, value_enum, default_value = "shooting")]
    method: MethodArg,
}

pub fn run(args: &SweepArgs) -> Result<()> {
    let base = args.config.load()?;
    let grid = commands::grid(&args.over)?;
    let method = match args.method {
        MethodArg::Shooting => Method::Shooting,
        MethodArg::Transient => Method::Transient,
    };
    let jobs = commands::jobs(args.jobs)?;
    if let Some(path) = &args.parquet {
        check_destination("--parquet", path)?;
    }
    let mut progress = Progress::new(grid.len(), "points");
    let swept = commands::run(&base, grid, method, jobs, |done| progress.update(done));
    progress.finish();
    let (grid, points) = (&swept.grid, &swept.points);

    let mut written = Vec::new();
    let json = (args.json || args.out_json.is_some()).then(|| {
        serde_json::to_string_pretty(&sweep_json(grid, points)).expect("sweep serialises")
    });
    if let (Some(path), Some(text)) = (&args.out_json, &json) {
        write_file("--out-json", path, &format!("{text}\n"))?;
        written.push(path.clone());
    }
    if let Some(path) = &args.csv {
        write_file("--csv", path, &sweep_csv(grid, points))?;
        written.push(path.clone());
    }
    if let Some(path) = &args.parquet {
        let table = sweep_table(&base, grid, points, &Provenance::of_command("sweep"))?;
        write_parquet("--parquet", path, &table)?;
        written.push(path.clone());
    }
    let ok = points.iter().filter(|p| p.outcome.is_ok()).count();
    if let Some(dir) = &args.plots {
        if ok > 0 {
            written.extend(plots(dir, &base, grid, points)?);
        }
    }
    match (&json, args.json) {
        (Some(text), true) => println!("{text}"),
        _ => print!("{}", table(grid, points)),
    }
    for path in &written {
        // stdout must stay pure JSON with --json.
        if args.json {
            eprintln!("wrote {}", path.display());
        } else {
            println!("wrote {}", path.display());
        }
    }
    match swept.all_failed() {
        Some(e) => Err(e.into()),
        None => Ok(()),
    }
}

fn write_file(option: &str, path: &Path, text: &str) -> Result<()> {
    Ok(std::fs::write(path, text)
        .map_err(|e| Error::file(option, path.display().to_string(), e))?)
}

/// Largest harmonic number over the points that succeeded.
fn harmonic_count(points: &[SweepPoint]) -> usize {
    points
        .iter()
        .map(|p| p.harmonics().len())
        .max()
        .unwrap_or(0)
}

/// L_px and L_py of harmonic n (1-based) of a point; NaN where absent.
fn levels(p: &SweepPoint, n: usize) -> (f64, f64) {
    p.harmonics()
        .get(n - 1)
        .and_then(|h| h.spl_db)
        .map_or((f64::NAN, f64::NAN), |l| (l.x, l.y))
}

/// A level in the table: two decimals, `-` where absent (NaN).
fn level_text(v: f64) -> String {
    if v.is_nan() {
        "-".to_string()
    } else {
        format!("{v:.2}")
    }
}

/// The default output: one row per grid point with L_px, L_py per harmonic.
fn table(grid: &Grid, points: &[SweepPoint]) -> String {
    let harmonics = harmonic_count(points);
    let widths: Vec<usize> = grid.axes.iter().map(|a| a.name.len().max(10)).collect();
    let mut s = format!(
        "{} grid points; L_px, L_py per mesh harmonic n in dB re 20 µPa (docs/model.md §9)\n",
        points.len()
    );
    for (a, w) in grid.axes.iter().zip(&widths) {
        s.push_str(&format!("{:>w$} ", a.name));
    }
    for n in 1..=harmonics {
        s.push_str(&format!(
            "{:>8}{:>8}",
            format!("L_px{n}"),
            format!("L_py{n}")
        ));
    }
    let mut s = s.trim_end().to_string();
    s.push('\n');
    for p in points {
        for ((a, &i), w) in grid.axes.iter().zip(&p.indices).zip(&widths) {
            s.push_str(&format!("{:>w$} ", a.text_value(i)));
        }
        match &p.outcome {
            Ok(_) => {
                for n in 1..=harmonics {
                    let (x, y) = levels(p, n);
                    s.push_str(&format!("{:>8}{:>8}", level_text(x), level_text(y)));
                }
            }
            Err(e) => s.push_str(&format!(" error: {e}")),
        }
        s.push('\n');
    }
    s
}

/// The human name of a swept parameter for titles (the dotted name without one).
fn human(name: &str) -> String {
    registry::human_name(name).unwrap_or_else(|| name.to_string())
}

const LEVEL_AXES: [(&str, &str); 2] = [("l_px", "L_px"), ("l_py", "L_py")];

/// Write the charts of `docs/sweep.md` into `dir`; returns the paths.
fn plots(dir: &Path, base: &ParamSet, grid: &Grid, points: &[SweepPoint]) -> Result<Vec<PathBuf>> {
    let harmonics = harmonic_count(points);
    let mut out = Vec::new();
    let first = &grid.axes[0];
    let level = |p: &SweepPoint, n: usize, which: usize| {
        let (x, y) = levels(p, n);
        [x, y][which]
    };
    for (which, (stem, name)) in LEVEL_AXES.iter().enumerate() {
        let y_label = format!("{name} [dB re 20 µPa]");
        if let [_, second] = &grid.axes[..] {
            for n in 1..=harmonics {
                let cells: Vec<(f64, f64, f64)> = points
                    .iter()
                    .map(|p| {
                        let (i, j) = (p.indices[0], p.indices[1]);
                        (first.values[i], second.values[j], level(p, n, which))
                    })
                    .collect();
                out.extend(heat_map(
                    dir.join(format!("{stem}_n{n}")),
                    &format!("{name}, mesh harmonic {n}"),
                    &registry::axis_label(first.name),
                    &registry::axis_label(second.name),
                    &cells,
                    &y_label,
                )?);
            }
        } else {
            let series: Vec<Series> = (1..=harmonics)
                .map(|n| {
                    let pts = points
                        .iter()
                        .map(|p| (first.values[p.indices[0]], level(p, n, which)))
                        .collect();
                    Series::new(format!("harmonic {n}"), pts)
                })
                .collect();
            out.extend(line_chart(
                dir.join(*stem),
                &format!("{name} per mesh harmonic vs {}", human(first.name)),
                &registry::axis_label(first.name),
                &y_label,
                &series,
            )?);
        }
    }
    if let Some(speed_axis) = grid.axes.iter().position(|a| a.name == SPEED) {
        out.extend(speed_plots(dir, base, grid, points, speed_axis, harmonics)?);
    }
    Ok(out)
}

/// Waterfalls of L_px and L_py over harmonic order and a Campbell diagram,
/// for the points at the first value of the other swept parameter (if any).
fn speed_plots(
    dir: &Path,
    base: &ParamSet,
    grid: &Grid,
    points: &[SweepPoint],
    speed_axis: usize,
    harmonics: usize,
) -> Result<Vec<PathBuf>> {
    let speeds = &grid.axes[speed_axis].values;
    let slice: Vec<&SweepPoint> = points
        .iter()
        .filter(|p| {
            p.indices
                .iter()
                .enumerate()
                .all(|(a, &i)| a == speed_axis || i == 0)
        })
        .collect();
    let other = grid
        .axes
        .iter()
        .enumerate()
        .find(|(a, _)| *a != speed_axis)
        .map(|(_, axis)| {
            let unit = registry::find(axis.name).map_or("-", |p| p.unit);
            let unit = if unit == "-" {
                String::new()
            } else {
                format!(" {unit}")
            };
            format!(" at {} = {}{unit}", human(axis.name), axis.text_value(0))
        })
        .unwrap_or_default();
    let picked = waterfall_picks(slice.len());
    let mut out = Vec::new();
    for (which, (stem, name)) in LEVEL_AXES.iter().enumerate() {
        let spectra: Vec<RpmSpectrum> = picked
            .iter()
            .map(|&i| slice[i])
            .filter(|p| p.outcome.is_ok())
            .map(|p| RpmSpectrum {
                rpm: speeds[p.indices[speed_axis]],
                points: (1..=harmonics)
                    .map(|n| {
                        let (x, y) = levels(p, n);
                        (n as f64, [x, y][which])
                    })
                    .collect(),
            })
            .collect();
        out.extend(waterfall(
            dir.join(format!("waterfall_{stem}")),
            &format!("{name} per mesh harmonic, stacked by speed{other}"),
            "mesh harmonic n",
            &format!("{name} [dB re 20 µPa]"),
            &spectra,
            WATERFALL_OFFSET_DB,
        )?);
    }
    // Natural frequencies do not depend on the speed: those of the slice's
    // first point, which is grid point 0.
    let params = grid.params(base, 0)?;
    let typed = params.typed();
    let system = GearSystem::from_params(&typed)?;
    let modes = natural_frequencies(&system);
    let naturals: Vec<f64> = if typed.analysis.model.is_six_dof() {
        modes.six_dof_hz.to_vec()
    } else {
        modes.one_dof_hz.clone()
    };
    let (lo, hi) = (speeds[0], speeds[speeds.len() - 1]);
    let range = if hi > lo {
        (lo, hi)
    } else {
        (0.95 * lo, 1.05 * lo.max(1.0))
    };
    let teeth = typed.gear.pinion.teeth;
    out.extend(campbell(
        dir.join("campbell"),
        &format!("Campbell diagram: mesh harmonics and LTI natural frequencies{other}"),
        range,
        harmonics.max(1),
        teeth,
        &naturals,
    )?);
    Ok(out)
}

/// The grid indices (of `n` speeds) whose spectra the waterfall draws: at most
/// [`WATERFALL_STEPS`] + 1 at one even index step, from the first speed. The
/// last speed is included when a step of at least half the largest divides
/// the grid; otherwise the steps stay even and the top end may be left out.
fn waterfall_picks(n: usize) -> Vec<usize> {
    if n <= WATERFALL_STEPS + 1 {
        return (0..n).collect();
    }
    let span = n - 1;
    let least = span.div_ceil(WATERFALL_STEPS);
    let step = (least..=span / (WATERFALL_STEPS / 2))
        .find(|s| span.is_multiple_of(*s))
        .unwrap_or(least);
    (0..n).step_by(step).collect()
}

#[cfg(test)]
mod tests {
    use super::waterfall_picks;

    #[test]
    fn waterfall_steps_are_even() {
        for n in 1..400 {
            let p = waterfall_picks(n);
            assert!(p.len() <= 13 && (n < 2 || p.len() >= 2), "{n}: {p:?}");
            let steps: Vec<usize> = p.windows(2).map(|w| w[1] - w[0]).collect();
            assert!(steps.windows(2).all(|w| w[0] == w[1]), "{n}: {p:?}");
            assert_eq!(p[0], 0);
        }
        assert_eq!(waterfall_picks(1000).last(), Some(&999));
    }
}
