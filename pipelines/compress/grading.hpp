#pragma once
/// \file Talbol (Talbot) grading: passing percentage P(d) = 100 (d / D)^n and the mass
/// fraction of each sieve class, as in the source study's Table 1.

#include <string>
#include <vector>

namespace pipelines {

/// A Talbol grading curve and its sieves.
struct Grading {
  double n = 0.4;        ///< Talbol exponent [-], in (0, 1]
  double d_max = 0.040;  ///< D, largest particle size [m], > 0
  /// Sieve apertures [m], ascending, > 0, last == D; default the study's 10, 20, 30, 40 mm.
  std::vector<double> sieves{0.010, 0.020, 0.030, 0.040};
};

/// Checks n in (0, 1], sieves positive and strictly ascending, D equal to the last sieve
/// (to 1e-9 relative). \throws std::invalid_argument naming the field and its value.
void validate(const Grading& g);

/// Passing percentage P(d) = 100 (d / D)^n [%] (Talbol formula), clamped to 100 above D.
/// \pre d >= 0, g valid.
double passing_percent(const Grading& g, double d);

/// One sieve class: particles passing `upper` and retained on `lower` (the first class has
/// lower = 0: everything finer than the first sieve).
struct GradingClass {
  double lower = 0;          ///< [m]
  double upper = 0;          ///< [m]
  double passing_upper = 0;  ///< P(upper) [%]
  double mass_percent = 0;   ///< P(upper) - P(lower) [%] (exact)
  /// As the source study's Table 1 gives it: the difference of the passing percentages
  /// rounded to 0.01 % (e.g. n = 0.4: 75.79 - 57.43 = 18.36, where the exact value is 18.351).
  double table_percent = 0;
};

/// The classes of a valid grading, finest first. \throws std::invalid_argument (validate).
std::vector<GradingClass> grading_classes(const Grading& g);

/// Table 1-like text: one row per sieve with passing and class percentages (2 decimals,
/// class = difference of the rounded passing percentages, as in Table 1).
std::string grading_table_text(const Grading& g);
/// The same as JSON text (sizes in mm, percentages in %).
std::string grading_json(const Grading& g);

}  // namespace pipelines
