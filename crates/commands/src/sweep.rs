//! `sweep`: steady-state analysis over a 1-D or 2-D grid of parameter values.

use std::num::NonZeroUsize;

use gearnoise_core::config::ParamSet;
use gearnoise_core::error::{Error, Result};
use gearnoise_model::analysis::{run_sweep, Grid, SweepPoint};
use gearnoise_model::dynamics::Method;

/// A finished sweep.
#[derive(Debug, Clone)]
pub struct Swept {
    /// The grid of `--over`.
    pub grid: Grid,
    /// One point per grid point, in grid order (failed points hold their error).
    pub points: Vec<SweepPoint>,
}

/// The worker threads of `--jobs` (None: the available parallelism).
pub fn jobs(requested: Option<usize>) -> Result<usize> {
    match requested {
        Some(0) => Err(Error::invalid("--jobs", 0, "a number of threads >= 1")),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, NonZeroUsize::get)),
    }
}

/// The grid of the `over` specs (`name=START:STOP:STEP`, once or twice).
pub fn grid(over: &[String]) -> Result<Grid> {
    Grid::parse(over)
}

/// Analyses every point of `grid` over `base` on `jobs` threads;
/// `on_done(points done)` reports progress.
pub fn run(
    base: &ParamSet,
    grid: Grid,
    method: Method,
    jobs: usize,
    on_done: impl FnMut(usize),
) -> Swept {
    let points = run_sweep(base, &grid, method, jobs, on_done);
    Swept { grid, points }
}

impl Swept {
    /// The error of a sweep none of whose points succeeded (the CLI's exit
    /// status 2), else None.
    pub fn all_failed(&self) -> Option<Error> {
        let ok = self.points.iter().filter(|p| p.outcome.is_ok()).count();
        match self.points.iter().find_map(|p| p.outcome.as_ref().err()) {
            Some(first) if ok == 0 => Some(Error::Unsupported(format!(
                "all {} grid points failed; the first: {first}",
                self.points.len()
            ))),
            _ => None,
        }
    }
}
