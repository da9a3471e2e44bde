#include "pipelines/compress/grading.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace pipelines {
namespace {
std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g mm", m * 1e3);
  return buf;
}
}  // namespace

void validate(const Grading& g) {
  if (!(g.n > 0.0 && g.n <= 1.0) || !std::isfinite(g.n))
    throw std::invalid_argument("grading exponent n = " + std::to_string(g.n) +
                                "; the Talbol exponent must be in (0, 1]");
  if (!(g.d_max > 0.0) || !std::isfinite(g.d_max))
    throw std::invalid_argument("largest size D = " + mm(g.d_max) + "; must be > 0");
  if (g.sieves.empty()) throw std::invalid_argument("no sieves given; e.g. 10,20,30,40 mm");
  for (std::size_t k = 0; k < g.sieves.size(); ++k) {
    if (!(g.sieves[k] > 0.0) || !std::isfinite(g.sieves[k]))
      throw std::invalid_argument("sieve " + std::to_string(k + 1) + " = " + mm(g.sieves[k]) +
                                  "; apertures must be > 0");
    if (k > 0 && !(g.sieves[k] > g.sieves[k - 1]))
      throw std::invalid_argument("sieves out of order: sieve " + std::to_string(k + 1) + " = " +
                                  mm(g.sieves[k]) + " is not larger than sieve " +
                                  std::to_string(k) + " = " + mm(g.sieves[k - 1]) +
                                  "; give them ascending");
  }
  if (std::abs(g.sieves.back() - g.d_max) > 1e-9 * g.d_max)
    throw std::invalid_argument("largest size D = " + mm(g.d_max) +
                                " differs from the last sieve " + mm(g.sieves.back()) +
                                "; the last sieve must be D");
}

double passing_percent(const Grading& g, double d) {
  if (d >= g.d_max) return 100.0;
  return 100.0 * std::pow(d / g.d_max, g.n);
}

std::vector<GradingClass> grading_classes(const Grading& g) {
  validate(g);
  std::vector<GradingClass> out;
  double lower = 0.0, p_lower = 0.0;
  auto round2 = [](double v) { return std::round(v * 100.0) / 100.0; };
  for (double s : g.sieves) {
    GradingClass c;
    c.lower = lower;
    c.upper = s;
    c.passing_upper = passing_percent(g, s);
    c.mass_percent = c.passing_upper - p_lower;
    c.table_percent = round2(c.passing_upper) - round2(p_lower);
    out.push_back(c);
    lower = s;
    p_lower = c.passing_upper;
  }
  return out;
}

std::string grading_table_text(const Grading& g) {
  const std::vector<GradingClass> cls = grading_classes(g);
  std::ostringstream s;
  char buf[160];
  std::snprintf(buf, sizeof buf, "Talbol grading n = %g, D = %g mm: P = 100 (d/D)^n\n", g.n,
                g.d_max * 1e3);
  s << buf;
  s << "  sieve [mm]   passing [%]   class [mm]    mass in class [%]\n";
  for (const GradingClass& c : cls) {
    std::snprintf(buf, sizeof buf, "  %10g   %11.2f   %4g-%-6g   %17.2f\n", c.upper * 1e3,
                  c.passing_upper, c.lower * 1e3, c.upper * 1e3, c.table_percent);
    s << buf;
  }
  return s.str();
}

std::string grading_json(const Grading& g) {
  const std::vector<GradingClass> cls = grading_classes(g);
  nlohmann::json j;
  j["formula"] = "P = 100 (d/D)^n";
  j["n"] = g.n;
  j["d_max_mm"] = g.d_max * 1e3;
  for (const GradingClass& c : cls)
    j["classes"].push_back({{"lower_mm", c.lower * 1e3},
                            {"upper_mm", c.upper * 1e3},
                            {"passing_percent", c.passing_upper},
                            {"mass_percent", c.mass_percent},
                            {"table_percent", c.table_percent}});
  j["table_percent_rule"] = "difference of the passing percentages rounded to 0.01 % (Table 1)";
  return j.dump(2) + "\n";
}

}  // namespace pipelines
