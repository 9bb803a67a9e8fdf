//! The normal distribution with IEEE-754 basic operations only.
//!
//! Grasp strengths are normal (`docs/motion.md`), so hold probabilities are values of the
//! standard normal distribution function `Phi`. Trajectory files must be byte-identical on
//! every machine, and the platform's `exp`, `ln` and `erfc` differ in their last bits, so
//! they are computed here (as [`super::angle`] does for angles): argument reduction, then
//! truncated series or continued fractions whose remainders are below 1e-16 relative, and
//! for `erfcx` a table of its values at 65 nodes with a Taylor polynomial between them.

use std::f64::consts::{FRAC_1_SQRT_2, LOG2_E};

// The constants keep the digits of their published tables (more than an f64 holds; the
// parsed values are the nearest doubles either way).
/// `ln 2` split so that `k * LN2_HI` is exact for `|k| < 2^11` (Cody and Waite).
#[allow(clippy::excessive_precision)]
const LN2_HI: f64 = 6.931_471_803_691_238_164_9e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
/// `1 / sqrt(pi)`.
#[allow(clippy::excessive_precision)]
const FRAC_1_SQRT_PI: f64 = 0.564_189_583_547_756_286_9;
/// `1 / sqrt(2 pi)`.
#[allow(clippy::excessive_precision)]
const FRAC_1_SQRT_2PI: f64 = 0.398_942_280_401_432_677_9;

/// `2^k` for `-1022 <= k <= 1023`, exactly.
fn pow2(k: i32) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// `e^x`.
pub fn exp(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x > 709.78 {
        return f64::INFINITY;
    }
    if x < -745.2 {
        return 0.0;
    }
    let k = (x * LOG2_E).round();
    // |r| <= ln2 / 2 + tiny: 16 terms leave a remainder below 0.35^17 / 17! < 2e-22.
    let r = (x - k * LN2_HI) - k * LN2_LO;
    let mut p = 1.0;
    for n in (1..=16).rev() {
        p = 1.0 + p * r / f64::from(n);
    }
    let k = k as i32;
    // Two factors keep both within the normal range (the result may be subnormal).
    let half = k / 2;
    p * pow2(half) * pow2(k - half)
}

/// `ln x` (`-inf` at 0, NaN below).
pub fn ln(x: f64) -> f64 {
    if x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 {
        return f64::NEG_INFINITY;
    }
    if x.is_infinite() {
        return x;
    }
    let (mut x, mut e) = (x, 0i32);
    if x < f64::MIN_POSITIVE {
        x *= pow2(54);
        e -= 54;
    }
    let bits = x.to_bits();
    e += ((bits >> 52) & 0x7ff) as i32 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | (1023u64 << 52));
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    // ln m = 2 atanh(s), |s| <= 0.1716: twelve odd terms leave below 0.03^12 / 25 < 1e-19.
    let s = (m - 1.0) / (m + 1.0);
    let z = s * s;
    let mut p = 0.0;
    for n in (0..12).rev() {
        p = 1.0 / f64::from(2 * n + 1) + z * p;
    }
    let e = f64::from(e);
    e * LN2_HI + (2.0 * s * p + e * LN2_LO)
}

/// `ln(1 + x)` for `|x| <= 1/2`, accurate for small `x`.
fn ln_1p(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        // Remainder below x^5 / 5 < 2e-21 relative to x.
        x * (1.0 - x * (0.5 - x * (1.0 / 3.0 - x * 0.25)))
    } else {
        ln(1.0 + x)
    }
}

/// `erfcx(k / 8)` for `k = 0..=64`, each the double nearest the true value (computed with
/// 50 significant digits by mpmath's `erfc` and `exp`).
#[allow(clippy::excessive_precision, clippy::unreadable_literal)]
const ERFCX_NODES: [f64; 65] = [
    1.0,
    0.8732218450821508,
    0.7703465477309968,
    0.6858572331012929,
    0.6156903441929259,
    0.5568138808733625,
    0.5069376502931449,
    0.464311583202669,
    0.427583576155807,
    0.3956980795529959,
    0.3678229164523611,
    0.3432958898621254,
    0.3215854164543175,
    0.30226120936348594,
    0.2849722347374364,
    0.2694299851646704,
    0.25539567631050575,
    0.24267036461265454,
    0.23108725873039188,
    0.22050569220490668,
    0.2108063640611436,
    0.201887554546017,
    0.1936620962790687,
    0.1860549346844711,
    0.17900115118138996,
    0.1724443521021736,
    0.16633534842682188,
    0.1606310681265444,
    0.1552936556088943,
    0.15028972247426936,
    0.14558972127503855,
    0.1411674197630518,
    0.13699945762506138,
    0.13306497124120825,
    0.12934527478598792,
    0.12582358819498807,
    0.12248480427384142,
    0.11931528862713332,
    0.11630270721024731,
    0.1134358772147405,
    0.11070463773306863,
    0.10809973724654746,
    0.1056127354688918,
    0.10323591747815693,
    0.10096221839949909,
    0.09878515717340754,
    0.09669877816971392,
    0.09469759959536303,
    0.09277656780053835,
    0.09093101671883685,
    0.08915663178727438,
    0.0874494177846225,
    0.08580567010489461,
    0.08422194904914018,
    0.08269505677505307,
    0.081222016591888,
    0.07980005432915294,
    0.07842658154261602,
    0.0770991803512599,
    0.07581558972469768,
    0.07457369306287669,
    0.07337150692917299,
    0.07220717081466976,
    0.07107893782589438,
    0.06998516620088092,
];

/// Nodes per unit of `z` in [`ERFCX_NODES`].
const ERFCX_STEP: f64 = 8.0;

/// `1 / n` for the Taylor coefficients' recurrence.
const INV: [f64; 11] = [
    0.0,
    1.0,
    0.5,
    1.0 / 3.0,
    0.25,
    0.2,
    1.0 / 6.0,
    1.0 / 7.0,
    0.125,
    1.0 / 9.0,
    0.1,
];

/// The scaled complementary error function `e^(z^2) erfc(z)` for `z >= 0`, to about 3e-16
/// relative (docs/motion.md, "Speed").
///
/// Below 8: the Taylor polynomial of degree 10 about the nearest node `z0 = k / 8`
/// (`|h| <= 1/16`). `y = erfcx` solves `y' = 2 z y - 2 / sqrt(pi)`, so its Taylor
/// coefficients `a_n = y^(n)(z0) / n!` follow from `a_0 = y(z0)` by `a_1 = 2 z0 a_0 - 2 /
/// sqrt(pi)` and `a_(n+1) = (2 z0 a_n + 2 a_(n-1)) / (n + 1)`; the first neglected term is
/// below 3e-17 of the sum. From 8: Laplace's continued fraction, `erfc z = e^(-z^2) / sqrt(pi)
/// / (z + (1/2) / (z + 1 / (z + (3/2) / (z + ...))))`, from 10 levels (below 2.1e-16 there).
fn erfcx(z: f64) -> f64 {
    if z < 8.0 {
        let k = (z * ERFCX_STEP + 0.5) as usize;
        let z0 = k as f64 / ERFCX_STEP;
        let h = z - z0;
        let mut a = [0.0f64; 11];
        a[0] = ERFCX_NODES[k];
        a[1] = 2.0 * z0 * a[0] - 2.0 * FRAC_1_SQRT_PI;
        for n in 1..10 {
            a[n + 1] = (2.0 * z0 * a[n] + 2.0 * a[n - 1]) * INV[n + 1];
        }
        a.iter().rev().fold(0.0, |s, &c| s * h + c)
    } else {
        let mut f = z;
        for n in (1..=10).rev() {
            f = z + f64::from(n) * 0.5 / f;
        }
        FRAC_1_SQRT_PI / f
    }
}

/// The standard normal distribution function `Phi(x)`.
pub fn phi_cdf(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    let z = x.abs() * FRAC_1_SQRT_2;
    let q = 0.5 * exp(-0.5 * x * x) * erfcx(z);
    if x >= 0.0 {
        1.0 - q
    } else {
        q
    }
}

/// `ln Phi(x)`, accurate in both tails.
pub fn ln_phi_cdf(x: f64) -> f64 {
    let z = x.abs() * FRAC_1_SQRT_2;
    if x >= 0.0 {
        ln_1p(-0.5 * exp(-0.5 * x * x) * erfcx(z))
    } else {
        -0.5 * x * x + ln(0.5 * erfcx(z))
    }
}

/// [`ln_phi_cdf`] and [`mills`] of one `x` together, sharing their `erfcx` and `exp`: the
/// same bits as the two calls, for half the work (the tension solver needs both at every
/// point it tries).
pub fn ln_phi_cdf_and_mills(x: f64) -> (f64, f64) {
    let z = x.abs() * FRAC_1_SQRT_2;
    let q = erfcx(z);
    if x >= 0.0 {
        let e = exp(-0.5 * x * x);
        (
            ln_1p(-0.5 * e * q),
            FRAC_1_SQRT_2PI * e / (1.0 - 0.5 * e * q),
        )
    } else {
        (-0.5 * x * x + ln(0.5 * q), 2.0 * FRAC_1_SQRT_2PI / q)
    }
}

/// The ratio `phi(x) / Phi(x)` of the standard normal density to its distribution function
/// (the derivative of `ln Phi`), without underflow in the lower tail.
pub fn mills(x: f64) -> f64 {
    let z = x.abs() * FRAC_1_SQRT_2;
    if x >= 0.0 {
        let e = exp(-0.5 * x * x);
        FRAC_1_SQRT_2PI * e / (1.0 - 0.5 * e * erfcx(z))
    } else {
        2.0 * FRAC_1_SQRT_2PI / erfcx(z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The version before the node table: the series below 2 and a fixed 60-level
    /// continued fraction from 2 (about 1.8e-13 relative near 2, where the series cancels).
    fn erfcx_60(z: f64) -> f64 {
        if z < 2.0 {
            let z2 = z * z;
            let (mut term, mut sum) = (z, z);
            for n in 1..=60 {
                term *= 2.0 * z2 / f64::from(2 * n + 1);
                sum += term;
                if term < 1e-17 * sum {
                    break;
                }
            }
            exp(z2) - 2.0 * FRAC_1_SQRT_PI * sum
        } else {
            let mut f = z;
            for n in (1..=60).rev() {
                f = z + f64::from(n) * 0.5 / f;
            }
            FRAC_1_SQRT_PI / f
        }
    }

    #[test]
    fn erfcx_matches_high_precision_values() {
        // (z, erfcx z rounded to the nearest double): mpmath, 50 significant digits.
        #[allow(clippy::excessive_precision, clippy::unreadable_literal)]
        const CASES: [(f64, f64); 71] = [
            (0.0, 1.0),
            (0.173, 0.8312297961706772),
            (0.346, 0.7040533330399865),
            (0.5189999999999999, 0.6060774736940275),
            (0.692, 0.5290831194659907),
            (0.865, 0.4674888192749336),
            (1.0379999999999998, 0.41742016183021596),
            (1.2109999999999999, 0.3761324363311082),
            (1.384, 0.34164430004870033),
            (1.557, 0.31250036447726776),
            (1.73, 0.287614246534148),
            (1.9029999999999998, 0.2661628636188765),
            (2.0759999999999996, 0.24751398804192423),
            (2.2489999999999997, 0.23117577723683375),
            (2.4219999999999997, 0.21676107052986504),
            (2.5949999999999998, 0.20396176661068613),
            (2.768, 0.19253018615765466),
            (2.941, 0.1822653430541921),
            (3.114, 0.17300271085796992),
            (3.287, 0.16460650932046236),
            (3.46, 0.15696382929904312),
            (3.6329999999999996, 0.1499801137187157),
            (3.8059999999999996, 0.1435756492992196),
            (3.9789999999999996, 0.13768281915089942),
            (4.151999999999999, 0.13224393349043115),
            (4.324999999999999, 0.12720950351054114),
            (4.497999999999999, 0.1225368577924452),
            (4.670999999999999, 0.11818902559241741),
            (4.843999999999999, 0.1141338296124177),
            (5.0169999999999995, 0.11034314437867836),
            (5.1899999999999995, 0.10679228642808061),
            (5.3629999999999995, 0.10345951007527596),
            (5.536, 0.10032558826925188),
            (5.709, 0.09737346242403623),
            (5.882, 0.09458794847018981),
            (6.055, 0.09195548897389486),
            (6.228, 0.08946394319427185),
            (6.401, 0.08710240853441518),
            (6.574, 0.08486106808999894),
            (6.747, 0.08273105998811513),
            (6.92, 0.0807043649964348),
            (7.092999999999999, 0.07877370951306614),
            (7.265999999999999, 0.07693248155447356),
            (7.438999999999999, 0.0751746577685689),
            (7.611999999999999, 0.07349473983274799),
            (7.784999999999999, 0.0718876988679077),
            (7.957999999999999, 0.07034892672160258),
            (8.131, 0.0688741931561243),
            (8.303999999999998, 0.06745960812802186),
            (8.476999999999999, 0.06610158847045934),
            (8.649999999999999, 0.06479682839364401),
            (8.822999999999999, 0.06354227330519448),
            (8.995999999999999, 0.06233509652485221),
            (9.168999999999999, 0.0611726785288606),
            (9.341999999999999, 0.06005258841066598),
            (9.514999999999999, 0.058972567287974655),
            (9.687999999999999, 0.05793051342296865),
            (9.860999999999999, 0.056924468853736115),
            (10.033999999999999, 0.055952607361611645),
            (10.206999999999999, 0.05501322362188698),
            (0.001, 0.9988726200811514),
            (0.0625, 0.9332062486492742),
            (1.9999, 0.2554063563747341),
            (2.0, 0.25539567631050575),
            (4.03125, 0.1359947125669697),
            (7.99, 0.07007143671795267),
            (8.0, 0.06998516620088092),
            (8.01, 0.06989910630474705),
            (13.7, 0.041072879972456774),
            (50.0, 0.011281536265323773),
            (1000.0, 0.0005641893014533876),
        ];
        let (mut worst, mut worst_60) = (0.0f64, 0.0f64);
        for (z, want) in CASES {
            let rel = (erfcx(z) - want).abs() / want;
            assert!(rel <= 4e-16, "erfcx({z}) = {}, want {want}", erfcx(z));
            worst = worst.max(rel);
            worst_60 = worst_60.max((erfcx_60(z) - want).abs() / want);
        }
        eprintln!(
            "erfcx against mpmath: {worst:e} relative at most (the 60-level version {worst_60:e})"
        );
    }

    #[test]
    fn erfcx_agrees_with_the_60_level_version_on_a_dense_grid() {
        // Every 1/4096 up to 30: within the old version's own error (cancellation below 2).
        let (mut worst, mut worst_above_2) = (0.0f64, 0.0f64);
        for i in 0..=30 * 4096 {
            let z = f64::from(i) / 4096.0;
            let (new, old) = (erfcx(z), erfcx_60(z));
            let rel = (new - old).abs() / old;
            worst = worst.max(rel);
            if z >= 2.0 {
                worst_above_2 = worst_above_2.max(rel);
            }
        }
        assert!(
            worst < 2.5e-13 && worst_above_2 < 5e-16,
            "{worst:e} {worst_above_2:e}"
        );
        eprintln!("erfcx against the 60-level version: {worst:e} relative at most, {worst_above_2:e} from z = 2");
    }

    #[test]
    fn exp_and_ln_match_the_platform_to_an_ulp_or_two() {
        // The normal range (subnormal results keep fewer bits).
        let mut x = -708.0;
        while x < 709.0 {
            let (a, b) = (exp(x), x.exp());
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b,
                "exp {x}: {a} vs {b}"
            );
            x += 0.737;
        }
        for &x in &[
            1e-310, 1e-300, 1e-5, 0.3, 0.999_999, 1.0, 1.5, 2.0, 7.0, 1e20, 1e300,
        ] {
            let (a, b) = (ln(x), x.ln());
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0),
                "ln {x}: {a} vs {b}"
            );
        }
        assert_eq!(ln(1.0), 0.0);
        assert_eq!(exp(0.0), 1.0);
    }

    #[test]
    fn phi_matches_reference_values() {
        // Reference: 0.5 * erfc(-x / sqrt 2) from Python's math.erfc (correct to an ulp of
        // its argument, whose rounding alone moves Phi(-10) by 1e-14 relative).
        let cases = [
            (-10.0, 7.619853024160593e-24),
            (-5.0, 2.866515718791946e-07),
            (-2.5, 0.006209665325776139),
            (-1.0, 0.15865525393145707),
            (-0.1, 0.460172162722971),
            (0.0, 0.5),
            (0.5, 0.6914624612740131),
            (2.0, 0.9772498680518208),
            (3.0, 0.9986501019683699),
            (8.0, 0.9999999999999993),
        ];
        for (x, want) in cases {
            let got = phi_cdf(x);
            assert!(
                (got - want).abs() <= 5e-14 * want,
                "Phi({x}) = {got}, want {want}"
            );
        }
        // The logarithm and the ratio in the far tails, against their asymptotics.
        let x = -30.0f64;
        let asym = -x * x / 2.0 - (-x).ln() - 0.5 * (2.0 * std::f64::consts::PI).ln();
        assert!((ln_phi_cdf(x) - asym).abs() < 2e-3, "{}", ln_phi_cdf(x));
        assert!((mills(x) + x).abs() < 0.04, "{}", mills(x));
        assert!(ln_phi_cdf(8.0) < 0.0 && ln_phi_cdf(8.0) > -1e-15);
        // The pair shares its work and keeps the bits of the two functions.
        for i in -400..400 {
            let x = f64::from(i) * 0.0731;
            let (l, m) = ln_phi_cdf_and_mills(x);
            assert_eq!(l.to_bits(), ln_phi_cdf(x).to_bits(), "{x}");
            assert_eq!(m.to_bits(), mills(x).to_bits(), "{x}");
        }
        // phi / Phi against a difference quotient of ln Phi.
        for &x in &[-6.0, -1.3, 0.0, 0.7, 3.0] {
            let h = 1e-5;
            let dq = (ln_phi_cdf(x + h) - ln_phi_cdf(x - h)) / (2.0 * h);
            assert!((dq - mills(x)).abs() < 1e-7 * mills(x).max(1.0), "{x}");
        }
    }
}
