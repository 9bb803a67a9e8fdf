//! The normal distribution with IEEE-754 basic operations only.
//!
//! Grasp strengths are normal (`docs/motion.md`), so hold probabilities are values of the
//! standard normal distribution function `Phi`. Trajectory files must be byte-identical on
//! every machine, and the platform's `exp`, `ln` and `erfc` differ in their last bits, so
//! they are computed here (as [`super::angle`] does for angles): argument reduction, then
//! truncated series or continued fractions whose remainders are below 1e-16 relative.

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

/// The scaled complementary error function `e^(z^2) erfc(z)` for `z >= 0`.
fn erfcx(z: f64) -> f64 {
    if z < 2.0 {
        // erf z = 2/sqrt(pi) e^(-z^2) sum 2^n z^(2n+1) / (1 3 5 ... (2n+1)): positive
        // terms, no cancellation; at z < 2 the terms fall below 1e-17 of the sum by n = 48.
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
        // Laplace's continued fraction erfc z = e^(-z^2)/sqrt(pi) / (z + (1/2)/(z + 1/(z +
        // (3/2)/(z + ...)))), evaluated from a fixed depth: 60 levels converge below 1e-16
        // at z = 2 (fewer would do further out; a fixed depth keeps the cost flat).
        let mut f = z;
        for n in (1..=60).rev() {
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
