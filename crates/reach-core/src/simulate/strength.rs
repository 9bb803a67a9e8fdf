//! Grasp strengths: the pull-out strength distribution of an anchor, and the normal
//! distribution function the slip probabilities are checked against.

use crate::motion::Limits;
use crate::{Cell, World};

/// A grasp's pull-out strength distribution: normal, mean and standard deviation in N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strength {
    /// Mean (N).
    pub mean: f64,
    /// Standard deviation (N).
    pub sd: f64,
}

/// The strength distribution of a grasp on `cell`: mean `tension_max`, sd `tension_max / 5`
/// (the Stanford group's default when no perception is available). The one place to switch
/// to the world's own distribution (`world: (grasp: ...)`) when scenarios carry one.
pub fn grasp_strength(_world: &World, lim: &Limits, _cell: Cell) -> Strength {
    Strength {
        mean: lim.tension_max,
        sd: lim.tension_max / 5.0,
    }
}

/// The standard normal distribution function, `Phi(x) = erfc(-x / sqrt 2) / 2`, with the
/// complementary error function of Numerical Recipes' `erfcc` (Chebyshev fit, fractional
/// error below 1.2e-7 everywhere).
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_cdf_known_values() {
        for (x, p) in [
            (0.0, 0.5),
            (1.0, 0.841_344_746),
            (-1.96, 0.024_997_895),
            (3.0, 0.998_650_102),
        ] {
            assert!((normal_cdf(x) - p).abs() < 1e-6, "Phi({x})");
        }
    }
}
