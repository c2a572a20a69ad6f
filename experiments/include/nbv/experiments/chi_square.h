#pragma once

namespace nbv::experiments {

/// The regularised lower incomplete gamma function P(a, x) = gamma(a, x) / Gamma(a), for
/// a > 0 and x >= 0: by its power series below x = a + 1 and by the continued fraction of
/// Q = 1 - P above (Numerical Recipes, 3rd ed., Sec. 6.2), to about 1e-14 relative.
/// Throws std::invalid_argument for a <= 0, x < 0 or non-finite arguments.
double RegularizedGammaP(double a, double x);

/// The chi-square distribution function with `dof` > 0 degrees of freedom:
/// P(dof / 2, x / 2); 0 for x <= 0.
double ChiSquareCdf(double x, double dof);

/// The inverse of ChiSquareCdf (scipy.stats.chi2.ppf): the x with ChiSquareCdf(x, dof) = p,
/// for p in (0, 1), found by bisection on the exact distribution function (not an
/// approximation such as Wilson-Hilferty), so it is as accurate as ChiSquareCdf.
/// Throws std::invalid_argument naming the value for p outside (0, 1) or dof <= 0.
double ChiSquareQuantile(double p, double dof);

}  // namespace nbv::experiments
