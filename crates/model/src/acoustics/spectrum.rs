//! Harmonic amplitudes of periodic sampled signals (docs/model.md §8).

use rustfft::{num_complex::Complex, FftPlanner};

/// Complex single-sided spectrum of one period sampled at N equally spaced
/// points: X_n = (2/N) Σ x_k e^{−2πi nk/N} for n ≥ 1, X_0 = mean.
/// |X_n| is the single-sided peak amplitude of harmonic n of the period.
pub fn single_sided_spectrum(samples: &[f64]) -> Vec<Complex<f64>> {
    let n = samples.len();
    if n == 0 {
        return Vec::new();
    }
    let mut buf: Vec<Complex<f64>> = samples.iter().map(|&x| Complex::new(x, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);
    buf.truncate(n / 2 + 1);
    for (i, c) in buf.iter_mut().enumerate() {
        *c *= if i == 0 || (n.is_multiple_of(2) && i == n / 2) {
            1.0 / n as f64
        } else {
            2.0 / n as f64
        };
    }
    buf
}

/// Peak amplitudes |X_n| for n = 1..=count of a signal whose samples span
/// `periods` periods of the fundamental (harmonic n is FFT bin n·periods).
pub fn harmonic_amplitudes(samples: &[f64], periods: usize, count: usize) -> Vec<f64> {
    let spec = single_sided_spectrum(samples);
    (1..=count)
        .map(|n| spec.get(n * periods).map_or(0.0, |c| c.norm()))
        .collect()
}
