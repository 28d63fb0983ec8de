//! Image metrics (S3 eqs 13–16) on constructed images with known answers
//! and against slow f64 references.

mod common;

use beatsim_kernels::metrics::{
    Image, LogBase, MetricError, SsimConstants, entropy, mutual_information,
    mutual_information_counts_len, ncc, ncc_zero_mean, nmse, ssim_global, ssim_windowed,
    ssim_windowed_map,
};
use common::SplitMix64;

fn random_image(w: usize, h: usize, seed: u64) -> Vec<f64> {
    let mut rng = SplitMix64(seed);
    // A smooth ramp plus noise, so windows are neither flat nor white.
    (0..w * h)
        .map(|k| 2.0 + 0.05 * (k % w) as f64 + 0.03 * (k / w) as f64 + rng.unit())
        .collect()
}

fn img(px: &[f64], w: usize, h: usize) -> Image<'_, f64> {
    Image::new(px, w, h).unwrap()
}

/// Slow windowed SSIM: separable Gaussian weights, one-pass moments
/// `E[x²] − μ²` (a different formulation from the library's two-pass one).
fn slow_ssim_map(a: &[f64], b: &[f64], w: usize, h: usize, c1: f64, c2: f64) -> Vec<f64> {
    let g: Vec<f64> = (0..11)
        .map(|i| (-((i as f64 - 5.0).powi(2)) / (2.0 * 1.5 * 1.5)).exp())
        .collect();
    let s: f64 = g.iter().sum();
    let g: Vec<f64> = g.iter().map(|x| x / s).collect();
    let mut out = Vec::new();
    for y0 in 0..=h - 11 {
        for x0 in 0..=w - 11 {
            let mut m = [0.0; 5];
            for j in 0..11 {
                for i in 0..11 {
                    let wt = g[i] * g[j];
                    let (p, q) = (a[(y0 + j) * w + x0 + i], b[(y0 + j) * w + x0 + i]);
                    m[0] += wt * p;
                    m[1] += wt * q;
                    m[2] += wt * p * p;
                    m[3] += wt * q * q;
                    m[4] += wt * p * q;
                }
            }
            let (va, vb, cov) = (m[2] - m[0] * m[0], m[3] - m[1] * m[1], m[4] - m[0] * m[1]);
            out.push(
                (2.0 * m[0] * m[1] + c1) * (2.0 * cov + c2)
                    / ((m[0] * m[0] + m[1] * m[1] + c1) * (va + vb + c2)),
            );
        }
    }
    out
}

#[test]
fn identical_images_are_perfect() {
    let (w, h) = (23, 17);
    let a = random_image(w, h, 1);
    let x = img(&a, w, h);
    let c = SsimConstants::wang2004(4.0).unwrap();
    assert_eq!(nmse(x, x).unwrap(), 0.0);
    assert!((ssim_global(x, x, SsimConstants::NONE).unwrap() - 1.0).abs() < 1e-15);
    assert!((ssim_global(x, x, c).unwrap() - 1.0).abs() < 1e-15);
    assert!((ssim_windowed(x, x, c).unwrap() - 1.0).abs() < 1e-14);
    assert!((ncc(x, x).unwrap() - 1.0).abs() < 1e-15);
    assert!((ncc_zero_mean(x, x).unwrap() - 1.0).abs() < 1e-15);
    for bins in [2, 8, 32] {
        let mut counts = vec![0; mutual_information_counts_len(bins)];
        let mut hist = vec![0; bins];
        let mi = mutual_information(x, x, bins, LogBase::Nats, &mut counts).unwrap();
        let hx = entropy(x, bins, LogBase::Nats, &mut hist).unwrap();
        assert!((mi - hx).abs() < 1e-14, "{bins} bins: MI {mi}, H {hx}");
        assert!(hx > 0.5 && hx <= (bins as f64).ln() + 1e-12);
    }
}

/// Integer-valued images whose bins are known by construction: value v of
/// 0..B−1 over the range [0, B−1] falls in bin v. MI(a, a) is then the
/// entropy of the designed frequencies, and a designed joint table gives
/// its MI in closed form.
#[test]
fn mutual_information_of_designed_histograms() {
    // Frequencies 1, 2, 3, 2 of four values (N = 8): H = −Σ p ln p.
    let a = [0.0, 1.0, 1.0, 2.0, 2.0, 2.0, 3.0, 3.0];
    let x = img(&a, 4, 2);
    let want_h: f64 = [1.0, 2.0, 3.0, 2.0]
        .iter()
        .map(|c: &f64| -(c / 8.0) * (c / 8.0).ln())
        .sum();
    let mut counts = [0; mutual_information_counts_len(4)];
    let mi = mutual_information(x, x, 4, LogBase::Nats, &mut counts).unwrap();
    assert!((mi - want_h).abs() < 1e-15);
    let bits = mutual_information(x, x, 4, LogBase::Bits, &mut counts).unwrap();
    assert!((bits - want_h / 2f64.ln()).abs() < 1e-15);
    // Joint counts (0,0): 3, (0,1): 1, (1,0): 1, (1,1): 3:
    // MI = ¾ ln(3/2) + ¼ ln(1/2) nats.
    let p = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
    let q = [0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0];
    let mut c2 = [0; mutual_information_counts_len(2)];
    let got = mutual_information(img(&p, 8, 1), img(&q, 8, 1), 2, LogBase::Nats, &mut c2).unwrap();
    let want = 0.75 * 1.5f64.ln() + 0.25 * 0.5f64.ln();
    assert!((got - want).abs() < 1e-15, "{got} vs {want}");
    assert_eq!(&c2[..4], &[3, 1, 1, 3]);
}

/// Independent uniform noise, N = 256², B = 16: the plug-in MI is
/// `χ²_{(B−1)²}/(2N)`, mean 225/131072 = 1.72·10⁻³ nats, standard deviation
/// √2·15/131072 = 1.62·10⁻⁴. Allow 5σ around the bias.
#[test]
fn independent_noise_has_only_the_estimator_bias() {
    let (w, h, bins) = (256, 256, 16);
    let n = (w * h) as f64;
    let mut rng = SplitMix64(77);
    let a: Vec<f64> = (0..w * h).map(|_| rng.unit()).collect();
    let b: Vec<f64> = (0..w * h).map(|_| rng.unit()).collect();
    let mut counts = vec![0; mutual_information_counts_len(bins)];
    let mi = mutual_information(
        img(&a, w, h),
        img(&b, w, h),
        bins,
        LogBase::Nats,
        &mut counts,
    )
    .unwrap();
    let dof = ((bins - 1) * (bins - 1)) as f64;
    let (bias, sd) = (dof / (2.0 * n), (2.0 * dof).sqrt() / (2.0 * n));
    eprintln!("independent noise: MI {mi:.4e} nats, predicted bias {bias:.4e} ± {sd:.2e}");
    assert!(
        (mi - bias).abs() < 5.0 * sd,
        "MI {mi:.3e}, bias {bias:.3e} ± {sd:.1e}"
    );
}

/// `b = s·a`: NMSE `(s − 1)²`, NCC 1, global SSIM
/// `((2sμ² + C₁)(2sσ² + C₂)) / (((1 + s²)μ² + C₁)((1 + s²)σ² + C₂))`, which
/// is `(2s/(1 + s²))² < 1` without constants; every window obeys the same
/// relation, so the windowed mean without constants has the same value.
#[test]
fn scaled_copies() {
    let (w, h) = (20, 14);
    let a = random_image(w, h, 5);
    let x = img(&a, w, h);
    let n = a.len() as f64;
    let mu = a.iter().sum::<f64>() / n;
    let var = a.iter().map(|v| (v - mu).powi(2)).sum::<f64>() / n;
    let c = SsimConstants::wang2004(5.0).unwrap();
    for s in [0.25, 0.5, 2.0, 3.0] {
        let b: Vec<f64> = a.iter().map(|v| s * v).collect();
        let y = img(&b, w, h);
        assert!((nmse(y, x).unwrap() - (s - 1.0).powi(2)).abs() < 1e-14);
        assert!((ncc(x, y).unwrap() - 1.0).abs() < 1e-15);
        assert!((ncc_zero_mean(x, y).unwrap() - 1.0).abs() < 1e-14);
        let plain = (2.0 * s / (1.0 + s * s)).powi(2);
        let g = ssim_global(x, y, SsimConstants::NONE).unwrap();
        assert!(
            (g - plain).abs() < 1e-14 && g < 1.0,
            "s = {s}: {g} vs {plain}"
        );
        let with = (2.0 * s * mu * mu + c.c1()) * (2.0 * s * var + c.c2())
            / (((1.0 + s * s) * mu * mu + c.c1()) * ((1.0 + s * s) * var + c.c2()));
        assert!((ssim_global(x, y, c).unwrap() - with).abs() < 1e-14);
        let wnd = ssim_windowed(x, y, SsimConstants::NONE).unwrap();
        assert!((wnd - plain).abs() < 1e-12, "windowed {wnd} vs {plain}");
    }
}

#[test]
fn anti_correlated_images() {
    let (w, h) = (12, 12);
    let a = random_image(w, h, 8);
    let neg: Vec<f64> = a.iter().map(|v| -2.0 * v).collect();
    assert!((ncc(img(&a, w, h), img(&neg, w, h)).unwrap() + 1.0).abs() < 1e-15);
    // A positive but inverted image: −1 only once the means are removed.
    let inv: Vec<f64> = a.iter().map(|v| 10.0 - v).collect();
    assert!((ncc_zero_mean(img(&a, w, h), img(&inv, w, h)).unwrap() + 1.0).abs() < 1e-14);
    assert!(ncc(img(&a, w, h), img(&inv, w, h)).unwrap() > 0.0);
}

/// Flat images have σ = 0: SSIM = (2cd + C₁)/(c² + d² + C₁) exactly, in
/// either form; without constants the denominator vanishes.
#[test]
fn flat_images() {
    let (w, h, cv, dv) = (13, 11, 3.0, 5.0);
    let (a, b) = (vec![cv; w * h], vec![dv; w * h]);
    let (x, y) = (img(&a, w, h), img(&b, w, h));
    let c = SsimConstants::wang2004(10.0).unwrap();
    let want = (2.0 * cv * dv + c.c1()) / (cv * cv + dv * dv + c.c1());
    assert!((ssim_global(x, y, c).unwrap() - want).abs() < 1e-15);
    assert!((ssim_windowed(x, y, c).unwrap() - want).abs() < 1e-14);
    assert!(matches!(
        ssim_global(x, y, SsimConstants::NONE),
        Err(MetricError::Degenerate { .. })
    ));
    assert!(matches!(
        ncc_zero_mean(x, y),
        Err(MetricError::Degenerate { .. })
    ));
    let mut counts = [0; mutual_information_counts_len(4)];
    assert_eq!(
        mutual_information(x, y, 4, LogBase::Nats, &mut counts).unwrap(),
        0.0
    );
}

#[test]
fn metrics_match_slow_references() {
    let (w, h) = (31, 19);
    let a = random_image(w, h, 21);
    let mut rng = SplitMix64(4);
    let b: Vec<f64> = a.iter().map(|v| 0.8 * v + 0.5 * rng.unit()).collect();
    let (x, y) = (img(&a, w, h), img(&b, w, h));
    let n = a.len() as f64;
    let dot = |p: &[f64], q: &[f64]| p.iter().zip(q).map(|(u, v)| u * v).sum::<f64>();
    let diff: Vec<f64> = b.iter().zip(&a).map(|(u, v)| u - v).collect();
    let want_nmse = dot(&diff, &diff) / dot(&a, &a);
    assert!((nmse(y, x).unwrap() - want_nmse).abs() < 1e-14 * want_nmse);
    let want_ncc = dot(&a, &b) / (dot(&a, &a) * dot(&b, &b)).sqrt();
    assert!((ncc(x, y).unwrap() - want_ncc).abs() < 1e-14);
    // Global SSIM from one-pass moments.
    let c = SsimConstants::wang2004(6.0).unwrap();
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (va, vb, cov) = (
        dot(&a, &a) / n - ma * ma,
        dot(&b, &b) / n - mb * mb,
        dot(&a, &b) / n - ma * mb,
    );
    let want_g = (2.0 * ma * mb + c.c1()) * (2.0 * cov + c.c2())
        / ((ma * ma + mb * mb + c.c1()) * (va + vb + c.c2()));
    assert!((ssim_global(x, y, c).unwrap() - want_g).abs() < 1e-12);
    // Windowed map.
    let slow = slow_ssim_map(&a, &b, w, h, c.c1(), c.c2());
    let mut map = vec![0.0; (w - 10) * (h - 10)];
    let mean = ssim_windowed_map(x, y, c, &mut map).unwrap();
    for (got, want) in map.iter().zip(&slow) {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    let slow_mean = slow.iter().sum::<f64>() / slow.len() as f64;
    assert!((mean - slow_mean).abs() < 1e-12);
    assert!((ssim_windowed(x, y, c).unwrap() - mean).abs() < 1e-15);
    assert!(mean < 0.99 && mean > 0.0);
    // MI from a histogram built with explicit bin edges.
    let bins = 6;
    let edges = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        v.iter()
            .map(|&p| {
                (0..bins)
                    .rev()
                    .find(|&k| p >= lo + (hi - lo) * k as f64 / bins as f64)
                    .unwrap()
            })
            .collect::<Vec<usize>>()
    };
    let (ia, ib) = (edges(&a), edges(&b));
    let mut joint = vec![0.0; bins * bins];
    for (&i, &j) in ia.iter().zip(&ib) {
        joint[i * bins + j] += 1.0 / n;
    }
    let mut want_mi = 0.0;
    for i in 0..bins {
        for j in 0..bins {
            let p = joint[i * bins + j];
            let px: f64 = (0..bins).map(|k| joint[i * bins + k]).sum();
            let py: f64 = (0..bins).map(|k| joint[k * bins + j]).sum();
            if p > 0.0 {
                want_mi += p * (p / (px * py)).ln();
            }
        }
    }
    let mut counts = vec![0; mutual_information_counts_len(bins)];
    let mi = mutual_information(x, y, bins, LogBase::Nats, &mut counts).unwrap();
    assert!((mi - want_mi).abs() < 1e-13, "{mi} vs {want_mi}");
    // f32 images agree to f32 rounding.
    let (a32, b32): (Vec<f32>, Vec<f32>) = (
        a.iter().map(|&v| v as f32).collect(),
        b.iter().map(|&v| v as f32).collect(),
    );
    let (x32, y32) = (
        Image::new(&a32, w, h).unwrap(),
        Image::new(&b32, w, h).unwrap(),
    );
    assert!((nmse(y32, x32).unwrap() - want_nmse).abs() < 1e-6);
    assert!((ssim_windowed(x32, y32, c).unwrap() - mean).abs() < 1e-5);
}

#[test]
fn bad_inputs_give_typed_errors() {
    let a = [1.0; 16];
    assert_eq!(Image::new(&a, 0, 4).unwrap_err(), MetricError::Empty);
    assert_eq!(Image::new(&a[..0], 0, 0).unwrap_err(), MetricError::Empty);
    assert_eq!(
        Image::new(&a, 5, 3).unwrap_err(),
        MetricError::LengthMismatch {
            expected: 15,
            actual: 16
        }
    );
    let mut nan = a;
    nan[7] = f64::NAN;
    assert_eq!(
        Image::new(&nan, 4, 4).unwrap_err(),
        MetricError::NotFinite { index: 7 }
    );
    let mut inf = a;
    inf[2] = f64::NEG_INFINITY;
    assert_eq!(
        Image::new(&inf, 4, 4).unwrap_err(),
        MetricError::NotFinite { index: 2 }
    );
    let (x, y) = (img(&a, 4, 4), img(&a, 8, 2));
    let mismatch = MetricError::SizeMismatch {
        first: (4, 4),
        second: (8, 2),
    };
    let c = SsimConstants::wang2004(1.0).unwrap();
    assert_eq!(nmse(x, y).unwrap_err(), mismatch);
    assert_eq!(ncc(x, y).unwrap_err(), mismatch);
    assert_eq!(ssim_global(x, y, c).unwrap_err(), mismatch);
    assert_eq!(ssim_windowed(x, y, c).unwrap_err(), mismatch);
    let mut counts = [0; mutual_information_counts_len(3)];
    assert_eq!(
        mutual_information(x, y, 3, LogBase::Nats, &mut counts).unwrap_err(),
        mismatch
    );
    assert!(matches!(
        ssim_windowed(x, x, c),
        Err(MetricError::TooSmall { min: 11, .. })
    ));
    assert_eq!(
        mutual_information(x, x, 4, LogBase::Nats, &mut counts).unwrap_err(),
        MetricError::BufferSize {
            expected: 24,
            actual: 15
        }
    );
    assert!(matches!(
        mutual_information(x, x, 0, LogBase::Nats, &mut []),
        Err(MetricError::BadParameter { parameter: "bins" })
    ));
    let zero = [0.0; 16];
    assert!(matches!(
        nmse(x, img(&zero, 4, 4)),
        Err(MetricError::Degenerate { .. })
    ));
    assert!(matches!(
        ncc(x, img(&zero, 4, 4)),
        Err(MetricError::Degenerate { .. })
    ));
    assert!(SsimConstants::new(f64::NAN, 0.03, 1.0).is_err());
    assert!(SsimConstants::wang2004(-1.0).is_err());
    let big = [0.0; 144];
    let mut wrong = [0.0; 3];
    assert!(matches!(
        ssim_windowed_map(img(&big, 12, 12), img(&big, 12, 12), c, &mut wrong),
        Err(MetricError::BufferSize { expected: 4, .. })
    ));
}
