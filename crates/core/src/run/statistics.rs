//! The statistics the experiments report: means with Student-t confidence intervals, medians.

/// The median of `xs` (the mean of the two middle values for an even count); NaN for none.
pub fn median(mut xs: Vec<f64>) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        (xs[n / 2 - 1] + xs[n / 2]) / 2.0
    }
}

/// How a sample of times spreads: what a profile prints of each phase.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Spread {
    /// The mean.
    pub mean: f64,
    /// The median.
    pub median: f64,
    /// The 95th percentile (nearest rank: the least value with at least 95% of the sample at
    /// or below it).
    pub p95: f64,
    /// The largest value.
    pub max: f64,
}

/// The [`Spread`] of `xs`; NaN throughout for none.
pub fn spread(mut xs: Vec<f64>) -> Spread {
    if xs.is_empty() {
        return Spread { mean: f64::NAN, median: f64::NAN, p95: f64::NAN, max: f64::NAN };
    }
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    let rank = (0.95 * n as f64).ceil() as usize;
    Spread {
        mean: xs.iter().sum::<f64>() / n as f64,
        p95: xs[rank.clamp(1, n) - 1],
        max: xs[n - 1],
        median: median(xs),
    }
}

/// The mean of `xs` and the half-width of its 95% confidence interval, from Student's t with
/// n - 1 degrees of freedom (20 sequences are too few for the normal's 1.96). NaN for an empty
/// sample; the half-width is NaN for a single value.
pub fn mean_ci95(xs: &[f64]) -> (f64, f64) {
    if xs.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    if xs.len() < 2 {
        return (mean, f64::NAN);
    }
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, student_t_quantile(0.975, n - 1.0) * (var / n).sqrt())
}

/// The `p`-quantile (0.5 < p < 1) of Student's t distribution with `df` degrees of freedom, by
/// bisection on its distribution function.
pub fn student_t_quantile(p: f64, df: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while student_t_cdf(hi, df) < p {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = (lo + hi) / 2.0;
        if student_t_cdf(mid, df) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo + hi) / 2.0
}

/// P(T <= t) for Student's t with `df` degrees of freedom, t >= 0.
fn student_t_cdf(t: f64, df: f64) -> f64 {
    1.0 - 0.5 * regularized_incomplete_beta(df / 2.0, 0.5, df / (df + t * t))
}

/// I_x(a, b), by the continued fraction of Numerical Recipes (`betacf`), using the symmetry
/// I_x(a, b) = 1 - I_{1-x}(b, a) where the fraction converges slowly.
fn regularized_incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front = (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_fraction(b, a, 1.0 - x) / b
    }
}

fn beta_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        for aa in
            [m * (b - m) * x / ((qam + m2) * (a + m2)), -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))]
        {
            d = 1.0 + aa * d;
            if d.abs() < TINY {
                d = TINY;
            }
            c = 1.0 + aa / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, n = 9).
fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x)Γ(1-x) = π / sin(πx).
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let sum = G[1..].iter().enumerate().fold(G[0], |acc, (i, g)| acc + g / (x + i as f64 + 1.0));
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(Vec::new()).is_nan());
    }

    #[test]
    fn spreads_take_the_nearest_rank_percentile() {
        let s = spread((1..=100).map(f64::from).rev().collect());
        assert_eq!((s.mean, s.median, s.p95, s.max), (50.5, 50.5, 95.0, 100.0));
        let s = spread(vec![3.0, 1.0, 2.0]);
        assert_eq!((s.median, s.p95, s.max), (2.0, 3.0, 3.0));
        assert!(spread(Vec::new()).p95.is_nan());
    }

    #[test]
    fn t_quantiles_match_the_tables() {
        // Two-sided 95% critical values from standard tables.
        for (df, want) in [(1.0, 12.7062), (3.0, 3.1824), (9.0, 2.2622), (19.0, 2.0930), (199.0, 1.9720)] {
            let got = student_t_quantile(0.975, df);
            assert!((got - want).abs() < 1e-3, "df {df}: {got} != {want}");
        }
        assert!((student_t_quantile(0.975, 1e6) - 1.95996).abs() < 1e-4);
    }

    #[test]
    fn confidence_interval_of_known_data() {
        let (m, ci) = mean_ci95(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, 2.5);
        // sample sd 1.290994, / sqrt(4) = 0.645497, * t(0.975, 3) = 3.182446
        assert!((ci - 2.054260).abs() < 1e-4, "{ci}");
        assert!(mean_ci95(&[5.0]).1.is_nan());
        assert!(mean_ci95(&[]).0.is_nan());
    }
}
