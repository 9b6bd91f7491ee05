//! Steady-state studies over parameter grids (`gearnoise sweep`).
//!
//! A [`Grid`] is one or two [`Axis`] values over numeric parameters; every grid
//! point is the base [`ParamSet`] with the swept values applied, analysed by
//! [`analyze`] (docs/model.md §8–§9). Points run in parallel on scoped threads and
//! come back in grid order whatever the scheduling, so the output is
//! deterministic. A point that fails keeps its error message; the others go on.
//!
//! The JSON ([`sweep_json`]) and CSV ([`sweep_csv`]) formats are documented in
//! `docs/sweep.md`.

use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use serde_json::{json, Value as Json};
use serde_norway::{Number, Value as Yaml};

use super::harmonics::{analyze, AnalysisReport, HarmonicRow};
use crate::config::{registry, Kind, ParamSet};
use crate::dynamics::Method;
use crate::error::{Error, Result};

/// The largest number of grid points a sweep accepts.
pub const MAX_POINTS: usize = 100_000;

/// The largest number of swept parameters.
pub const MAX_AXES: usize = 2;

/// The option named in grid errors.
const OVER: &str = "--over";

/// What `--over` accepts, for error messages.
const OVER_FORM: &str = "NAME=START:STOP:STEP over a numeric parameter, with STEP > 0 and \
                         STOP >= START, e.g. operating.speed_rpm=1000:5000:1000";

/// One swept parameter and its values, ascending.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted parameter name, e.g. `operating.speed_rpm`.
    pub name: &'static str,
    /// Values from START to STOP (inclusive) in steps of STEP.
    pub values: Vec<f64>,
    /// Whether the parameter is integer-valued (values are whole numbers).
    pub integer: bool,
}

/// Digits after the decimal point of a plain decimal literal (`None` with an exponent).
fn decimals(text: &str) -> Option<usize> {
    if text.contains(['e', 'E']) {
        return None;
    }
    Some(text.split_once('.').map_or(0, |(_, frac)| frac.len()))
}

/// `start + i·step` with the float rounding of the sum removed: rounded to
/// the decimals the user wrote (22.6 + 3·22.6 → 90.4), or to 12 significant
/// digits for literals with an exponent.
fn grid_value(start: f64, step: f64, i: usize, decimals: Option<usize>) -> f64 {
    let v = start + i as f64 * step;
    let text = match decimals {
        Some(d) if d <= 15 => format!("{v:.d$}"),
        _ => format!("{v:.11e}"),
    };
    text.parse().unwrap_or(v)
}

impl Axis {
    /// Parse `dotted.name=start:stop:step` (stop inclusive, with a tolerance
    /// of 1e-9 steps for float rounding: `1000:5000:1000` gives 5 values).
    /// The parameter must be a float or integer parameter of the registry;
    /// integer parameters need integer start, stop and step. The first and
    /// last values are checked against the parameter's accepted range.
    pub fn parse(spec: &str) -> Result<Axis> {
        let bad = |why: String| Error::invalid(OVER, spec, format!("{OVER_FORM} ({why})"));
        let (name, range) = spec
            .split_once('=')
            .ok_or_else(|| bad("no `=`".to_string()))?;
        let name = name.trim();
        let Some(param) = registry::find(name) else {
            let hint = match ParamSet::nasa_glenn().apply_set(&format!("{name}=0")) {
                Err(Error::UnknownParameter { hint, .. }) => hint,
                _ => String::new(),
            };
            return Err(bad(format!("unknown parameter `{name}`{hint}")));
        };
        let parts: Vec<&str> = range.split(':').map(str::trim).collect();
        let [start, stop, step] = parts[..] else {
            return Err(bad(format!(
                "`{range}` is not START:STOP:STEP (three numbers separated by `:`)"
            )));
        };
        let integer = match param.kind {
            Kind::Int { .. } => true,
            Kind::Float { .. } => false,
            _ => {
                return Err(bad(format!(
                    "`{name}` is not numeric: it accepts {}",
                    registry::accepted(&param.kind)
                )))
            }
        };
        let number = |what: &str, text: &str| -> Result<f64> {
            let v = if integer {
                text.parse::<i64>().ok().map(|i| i as f64)
            } else {
                text.parse::<f64>().ok().filter(|v| v.is_finite())
            };
            v.ok_or_else(|| {
                let kind = if integer {
                    "an integer"
                } else {
                    "a finite number"
                };
                bad(format!(
                    "{what} `{text}` is not {kind}; `{name}` accepts {}",
                    registry::accepted(&param.kind)
                ))
            })
        };
        let (a, b, s) = (
            number("START", start)?,
            number("STOP", stop)?,
            number("STEP", step)?,
        );
        if s <= 0.0 {
            return Err(bad(format!("STEP {step} is not > 0")));
        }
        if b < a {
            return Err(bad(format!("STOP {stop} is below START {start}")));
        }
        let intervals = ((b - a) / s + 1e-9).floor();
        if intervals >= MAX_POINTS as f64 {
            return Err(bad(format!("more than {MAX_POINTS} values")));
        }
        let count = intervals as usize + 1;
        let places = match (decimals(start), decimals(step)) {
            (Some(x), Some(y)) => Some(x.max(y)),
            _ => None,
        };
        let values: Vec<f64> = (0..count)
            .map(|i| {
                if integer {
                    a + i as f64 * s
                } else {
                    grid_value(a, s, i, places)
                }
            })
            .collect();
        let axis = Axis {
            name: param.name,
            values,
            integer,
        };
        // The accepted range is an interval: checking both ends checks all.
        let mut check = ParamSet::nasa_glenn();
        for i in [0, count - 1] {
            axis.apply(&mut check, i).map_err(|_| {
                bad(format!(
                    "the value {} is outside `{name}`'s range: it accepts {}",
                    axis.text_value(i),
                    registry::accepted(&param.kind)
                ))
            })?;
        }
        Ok(axis)
    }

    /// Set value `i` of this axis in `params`.
    pub fn apply(&self, params: &mut ParamSet, i: usize) -> Result<()> {
        let v = self.values[i];
        let number = if self.integer {
            Number::from(v as i64)
        } else {
            Number::from(v)
        };
        params.set_yaml(self.name, &Yaml::Number(number), None)
    }

    /// Value `i` as JSON: an integer for integer parameters.
    pub fn json_value(&self, i: usize) -> Json {
        let v = self.values[i];
        if self.integer {
            json!(v as i64)
        } else {
            json!(v)
        }
    }

    /// Value `i` as text (CSV cells, tables): integers without a decimal point.
    pub fn text_value(&self, i: usize) -> String {
        let v = self.values[i];
        if self.integer {
            format!("{}", v as i64)
        } else {
            format!("{v}")
        }
    }
}

/// One or two axes; the grid is their Cartesian product, in row-major order:
/// the first axis varies slowest, the last fastest.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The swept parameters, outermost first.
    pub axes: Vec<Axis>,
}

impl Grid {
    /// A grid from `--over` specs: one or two distinct parameters and at
    /// most [`MAX_POINTS`] points.
    pub fn parse(specs: &[String]) -> Result<Grid> {
        if specs.is_empty() || specs.len() > MAX_AXES {
            return Err(Error::invalid(
                OVER,
                format!("{} time(s)", specs.len()),
                format!("one or two `{OVER}` options ({OVER_FORM})"),
            ));
        }
        let axes = specs
            .iter()
            .map(|s| Axis::parse(s))
            .collect::<Result<Vec<_>>>()?;
        if axes.len() == 2 && axes[0].name == axes[1].name {
            return Err(Error::invalid(
                OVER,
                &specs[1],
                format!(
                    "two different parameters (`{}` is swept twice)",
                    axes[0].name
                ),
            ));
        }
        let points = axes
            .iter()
            .map(|a| a.values.len())
            .fold(1usize, usize::saturating_mul);
        if points > MAX_POINTS {
            return Err(Error::invalid(
                OVER,
                specs.join(" "),
                format!("a grid of at most {MAX_POINTS} points (this one has {points})"),
            ));
        }
        Ok(Grid { axes })
    }

    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// Whether the grid has no point (never, for a parsed grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The index into each axis of grid point `k` (row-major).
    pub fn indices(&self, k: usize) -> Vec<usize> {
        let mut rest = k;
        let mut out = vec![0; self.axes.len()];
        for (slot, axis) in out.iter_mut().zip(&self.axes).rev() {
            *slot = rest % axis.values.len();
            rest /= axis.values.len();
        }
        out
    }

    /// The parameters of grid point `k`: `base` with the swept values applied.
    pub fn params(&self, base: &ParamSet, k: usize) -> Result<ParamSet> {
        let mut p = base.clone();
        for (axis, i) in self.axes.iter().zip(self.indices(k)) {
            axis.apply(&mut p, i)?;
        }
        Ok(p)
    }
}

/// The outcome of one grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The index into each axis.
    pub indices: Vec<usize>,
    /// The analysis, or the error that stopped it.
    pub outcome: Result<AnalysisReport>,
}

impl SweepPoint {
    /// The harmonic rows (empty for a failed point).
    pub fn harmonics(&self) -> &[HarmonicRow] {
        self.outcome.as_ref().map_or(&[], |r| &r.harmonics)
    }
}

/// Analyse every grid point on `jobs` threads (at least 1) and return the
/// points in grid order. `on_done(finished)` runs on the calling thread after
/// each point, e.g. for a progress bar.
pub fn run_sweep(
    base: &ParamSet,
    grid: &Grid,
    method: Method,
    jobs: usize,
    mut on_done: impl FnMut(usize),
) -> Vec<SweepPoint> {
    let n = grid.len();
    let next = AtomicUsize::new(0);
    let mut slots: Vec<Option<Result<AnalysisReport>>> = vec![None; n];
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel();
        for _ in 0..jobs.clamp(1, n.max(1)) {
            let tx = tx.clone();
            let next = &next;
            scope.spawn(move || loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= n {
                    break;
                }
                let outcome = grid.params(base, k).and_then(|p| analyze(&p, method));
                if tx.send((k, outcome)).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for (done, (k, outcome)) in rx.into_iter().enumerate() {
            slots[k] = Some(outcome);
            on_done(done + 1);
        }
    });
    slots
        .into_iter()
        .enumerate()
        .map(|(k, outcome)| SweepPoint {
            indices: grid.indices(k),
            outcome: outcome.expect("every grid point was analysed"),
        })
        .collect()
}

/// The sweep as the `--json` document (keys in `docs/sweep.md`).
pub fn sweep_json(grid: &Grid, points: &[SweepPoint]) -> Json {
    let over: Vec<Json> = grid
        .axes
        .iter()
        .map(|a| {
            let values: Vec<Json> = (0..a.values.len()).map(|i| a.json_value(i)).collect();
            json!({ "name": a.name, "values": values })
        })
        .collect();
    let points: Vec<Json> = points
        .iter()
        .map(|p| {
            let values: serde_json::Map<String, Json> = grid
                .axes
                .iter()
                .zip(&p.indices)
                .map(|(a, &i)| (a.name.to_string(), a.json_value(i)))
                .collect();
            match &p.outcome {
                Ok(r) => json!({
                    "values": values,
                    "mesh_frequency_hz": r.mesh_frequency_hz,
                    "floquet_multiplier": r.floquet_multiplier,
                    "harmonics": r.harmonics,
                }),
                Err(e) => json!({ "values": values, "error": e.to_string() }),
            }
        })
        .collect();
    json!({ "over": over, "points": points })
}

/// The CSV columns after the swept parameters (see `docs/sweep.md`).
pub const CSV_COLUMNS: [&str; 18] = [
    "n",
    "frequency_hz",
    "dh_um",
    "ste_um",
    "dte_um",
    "a_px",
    "a_py",
    "a_gx",
    "a_gy",
    "f_px",
    "f_py",
    "f_gx",
    "f_gy",
    "l_px",
    "l_py",
    "l_min",
    "l_max",
    "error",
];

/// A CSV cell: quoted when it holds a comma, quote or line break (RFC 4180).
fn csv_cell(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// A number as a CSV cell: shortest round-trip decimal, empty if not finite
/// (e.g. the level of a zero pressure).
fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

/// The sweep as CSV: a header, then one row per point and harmonic; a
/// failed point has one row with its swept values, empty cells and `error`.
pub fn sweep_csv(grid: &Grid, points: &[SweepPoint]) -> String {
    let mut s = String::new();
    let header: Vec<&str> = grid
        .axes
        .iter()
        .map(|a| a.name)
        .chain(CSV_COLUMNS)
        .collect();
    s.push_str(&header.join(","));
    s.push('\n');
    for p in points {
        let swept: Vec<String> = grid
            .axes
            .iter()
            .zip(&p.indices)
            .map(|(a, &i)| a.text_value(i))
            .collect();
        let swept = swept.join(",");
        match &p.outcome {
            Ok(r) => {
                for h in &r.harmonics {
                    let (a, f) = (&h.accel_mps2, &h.bearing_force_n);
                    let l = h.spl_db.map_or([f64::NAN; 4], |l| [l.x, l.y, l.min, l.max]);
                    let cells: Vec<String> = [
                        h.frequency_hz,
                        h.dh_um,
                        h.ste_um,
                        h.dte_um,
                        a.px,
                        a.py,
                        a.gx,
                        a.gy,
                        f.px,
                        f.py,
                        f.gx,
                        f.gy,
                    ]
                    .into_iter()
                    .chain(l)
                    .map(num)
                    .collect();
                    let n = h.n.map_or(String::new(), |n| n.to_string());
                    let _ = writeln!(s, "{swept},{n},{},", cells.join(","));
                }
            }
            Err(e) => {
                let empty = ",".repeat(CSV_COLUMNS.len() - 1);
                let _ = writeln!(s, "{swept},{empty}{}", csv_cell(&e.to_string()));
            }
        }
    }
    s
}
