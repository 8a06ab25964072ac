//! One-sample Kolmogorov–Smirnov test, with the asymptotic and a parametric-bootstrap p-value.

use crate::rng::{flight_rng, FlightRng};

/// Result of a KS test.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct KsResult {
    /// The statistic D = sup |F_n − F|.
    pub statistic: f64,
    /// Classical p-value (Kolmogorov distribution with Stephens' small-sample correction).
    /// Optimistic when F was fitted to the same data.
    pub p_value: f64,
    /// Parametric-bootstrap p-value (refit on each synthetic sample), when computed.
    pub bootstrap_p_value: Option<f64>,
}

/// D = max over the sorted sample of max(i/n − F(x_i), F(x_i) − (i−1)/n).
pub fn ks_statistic(sample: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let mut x = sample.to_vec();
    x.sort_by(f64::total_cmp);
    let n = x.len() as f64;
    x.iter()
        .enumerate()
        .map(|(i, &v)| {
            let f = cdf(v);
            ((i as f64 + 1.0) / n - f).max(f - i as f64 / n)
        })
        .fold(0.0, f64::max)
}

/// P(D_n ≥ d) ≈ Q_KS((√n + 0.12 + 0.11/√n) d), Q_KS(λ) = 2 Σ_{k≥1} (−1)^{k−1} e^{−2k²λ²}.
pub fn kolmogorov_p_value(d: f64, n: usize) -> f64 {
    let sn = (n as f64).sqrt();
    let lambda = (sn + 0.12 + 0.11 / sn) * d;
    if lambda < 0.2 {
        return 1.0;
    }
    let mut sum = 0.0;
    for k in 1..=100 {
        let k = k as f64;
        let term = (-2.0 * k * k * lambda * lambda).exp();
        sum += if k as u64 % 2 == 1 { term } else { -term };
        if term < 1e-17 {
            break;
        }
    }
    (2.0 * sum).clamp(0.0, 1.0)
}

/// Parametric-bootstrap KS p-value (Lilliefors-type): with `fit` the estimator, `cdf` the
/// fitted CDF and `draw` a sampler from fitted parameters, draws `replicates` (≥ 500 advised)
/// samples of the same size from the fit to `sample`, refits each, and returns
/// (1 + #{D* ≥ D}) / (1 + replicates). Deterministic for `seed` (replicate r uses
/// [`flight_rng`]`(seed, r)`).
pub fn ks_bootstrap_p_value<P: Copy>(
    sample: &[f64],
    fit: impl Fn(&[f64]) -> Option<P>,
    cdf: impl Fn(&P, f64) -> f64,
    draw: impl Fn(&P, &mut FlightRng) -> f64,
    replicates: usize,
    seed: u64,
) -> Option<KsResult> {
    let p = fit(sample)?;
    let d = ks_statistic(sample, |x| cdf(&p, x));
    let mut buf = vec![0.0; sample.len()];
    let mut exceed = 0usize;
    for r in 0..replicates {
        let mut rng = flight_rng(seed, r as u64);
        buf.iter_mut().for_each(|v| *v = draw(&p, &mut rng));
        let Some(q) = fit(&buf) else { continue };
        if ks_statistic(&buf, |x| cdf(&q, x)) >= d {
            exceed += 1;
        }
    }
    Some(KsResult {
        statistic: d,
        p_value: kolmogorov_p_value(d, sample.len()),
        bootstrap_p_value: Some((1 + exceed) as f64 / (1 + replicates) as f64),
    })
}

/// KS test of `sample` against the lognormal fitted to it by MLE, with the parametric-bootstrap
/// p-value from `replicates` refits (seeded by `seed`).
///
/// # Errors
/// Those of [`fit_lognormal`](crate::stats::fit_lognormal).
pub fn ks_lognormal(sample: &[f64], replicates: usize, seed: u64) -> crate::error::Result<KsResult> {
    use super::fit::{fit_lognormal, LogNormal};
    fit_lognormal(sample)?;
    Ok(ks_bootstrap_p_value(
        sample,
        |x| fit_lognormal(x).ok(),
        |p: &LogNormal, x| p.cdf(x),
        |p: &LogNormal, rng| {
            let z: f64 = rand_distr::Distribution::sample(&rand_distr::StandardNormal, rng);
            (p.mu + p.sigma * z).exp()
        },
        replicates,
        seed,
    )
    .expect("the fit succeeded on the sample"))
}

/// KS test of `sample` against the Gumbel fitted to it by moments (Eq. 20), with the
/// parametric-bootstrap p-value from `replicates` refits (seeded by `seed`).
///
/// # Errors
/// Those of [`fit_gumbel`](crate::stats::fit_gumbel).
pub fn ks_gumbel(sample: &[f64], replicates: usize, seed: u64) -> crate::error::Result<KsResult> {
    use super::fit::fit_gumbel;
    use crate::wind_speed::Gumbel;
    fit_gumbel(sample)?;
    Ok(ks_bootstrap_p_value(
        sample,
        |x| fit_gumbel(x).ok(),
        |p: &Gumbel, x| p.cdf(x),
        |p: &Gumbel, rng| p.quantile(crate::rng::open_unit_f64(rng)),
        replicates,
        seed,
    )
    .expect("the fit succeeded on the sample"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistic_by_hand() {
        // sample 0.1, 0.5, 0.9 against U(0,1): D = max(1/3−0.1, 0.5−1/3, 2/3−0.5, ... 1−0.9, 0.9−2/3) = 0.2333
        let d = ks_statistic(&[0.9, 0.1, 0.5], |x| x);
        assert!((d - (0.9 - 2.0 / 3.0)).abs() < 1e-15);
    }

    #[test]
    fn bootstrap_accepts_a_true_lognormal_and_rejects_a_uniform() {
        let mut rng = flight_rng(11, 0);
        let ln: Vec<f64> = (0..300)
            .map(|_| {
                let z: f64 = rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut rng);
                (0.2 * z - 0.3).exp()
            })
            .collect();
        let r = ks_lognormal(&ln, 200, 1).unwrap();
        assert!(r.bootstrap_p_value.unwrap() > 0.05, "{r:?}");
        let un: Vec<f64> = (0..300).map(|_| 1.0 + crate::rng::unit_f64(&mut rng)).collect();
        let r = ks_lognormal(&un, 200, 1).unwrap();
        assert!(r.bootstrap_p_value.unwrap() < 0.01, "{r:?}");
        // a Gumbel sample is accepted as Gumbel
        let g = crate::wind_speed::Gumbel::from_mean_std(50.0, 2.0).unwrap();
        let gs: Vec<f64> = (0..300)
            .map(|_| g.quantile(crate::rng::open_unit_f64(&mut rng)))
            .collect();
        assert!(ks_gumbel(&gs, 200, 1).unwrap().bootstrap_p_value.unwrap() > 0.05);
    }

    #[test]
    fn p_value_reference_points() {
        // Asymptotic critical values: λ = 1.358 ↔ p = 0.05, λ = 1.628 ↔ p = 0.01
        let n = 1_000_000;
        let c = |lambda: f64| lambda / (n as f64).sqrt();
        assert!((kolmogorov_p_value(c(1.3581), n) - 0.05).abs() < 5e-4);
        assert!((kolmogorov_p_value(c(1.6276), n) - 0.01).abs() < 2e-4);
        assert_eq!(kolmogorov_p_value(0.0, 10), 1.0);
    }
}
