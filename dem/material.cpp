#include "dem/material.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace dem {
namespace {

[[noreturn]] void bad(std::string_view what, std::string_view field, double value,
                      std::string_view expected) {
  std::ostringstream s;
  s << what << ": " << field << " = " << value << " is not physical; expected " << expected;
  throw std::invalid_argument(s.str());
}

}  // namespace

Material resolved(const Material& m) {
  const std::string what = "material '" + m.name + "'";
  Material r = m;
  if (!(m.density > 0.0) || !std::isfinite(m.density))
    bad(what, "density", m.density, "> 0 kg/m^3");
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    bad(what, "poisson_ratio", m.poisson_ratio, "a value in (-1, 0.5)");
  if (m.youngs_modulus < 0.0 || !std::isfinite(m.youngs_modulus))
    bad(what, "youngs_modulus", m.youngs_modulus, "> 0 Pa");
  if (m.shear_modulus < 0.0 || !std::isfinite(m.shear_modulus))
    bad(what, "shear_modulus", m.shear_modulus, "> 0 Pa");
  const double k = 2.0 * (1.0 + m.poisson_ratio);
  if (m.youngs_modulus > 0.0 && m.shear_modulus > 0.0) {
    const double g_from_e = m.youngs_modulus / k;
    if (std::abs(g_from_e - m.shear_modulus) > 0.01 * m.shear_modulus) {
      std::ostringstream s;
      s << what << ": youngs_modulus = " << m.youngs_modulus
        << " Pa and shear_modulus = " << m.shear_modulus
        << " Pa disagree with poisson_ratio = " << m.poisson_ratio
        << " (E / (2 (1 + nu)) = " << g_from_e << " Pa); give one of them";
      throw std::invalid_argument(s.str());
    }
  } else if (m.youngs_modulus > 0.0) {
    r.shear_modulus = m.youngs_modulus / k;
  } else if (m.shear_modulus > 0.0) {
    r.youngs_modulus = m.shear_modulus * k;
  } else {
    throw std::invalid_argument(what + ": needs youngs_modulus or shear_modulus (> 0 Pa)");
  }
  return r;
}

void validate(const Interaction& c, std::string_view what) {
  if (!(c.restitution > 0.0 && c.restitution <= 1.0))
    bad(what, "restitution", c.restitution, "a value in (0, 1]");
  if (!(c.static_friction >= 0.0) || !std::isfinite(c.static_friction))
    bad(what, "static_friction", c.static_friction, ">= 0");
  if (!(c.rolling_friction >= 0.0) || !std::isfinite(c.rolling_friction))
    bad(what, "rolling_friction", c.rolling_friction, ">= 0");
}

double effective_youngs_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

double effective_shear_modulus(const Material& a, const Material& b) {
  // (2 - nu)/G with G = E / (2 (1 + nu)).
  return 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus +
                2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus);
}

double damping_beta(double restitution) {
  const double ln_e = std::log(restitution);
  return ln_e / std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
}

PairParams make_pair_params(double e_star, double g_star, double restitution, double mu_s,
                            double mu_r) {
  PairParams p;
  p.e_star = e_star;
  p.g_star = g_star;
  p.beta = damping_beta(restitution);
  p.mu_s = mu_s;
  p.mu_r = mu_r;
  p.stiffness_ratio_sqrt = 2.0 * std::sqrt(g_star / e_star);
  return p;
}

void MaterialTable::grow() {
  const int n = size();
  std::vector<Interaction> inter(n * n);
  std::vector<char> has(n * n, 0);
  const int old = n - 1;
  for (int a = 0; a < old; ++a)
    for (int b = 0; b < old; ++b) {
      inter[a * n + b] = interactions_[a * old + b];
      has[a * n + b] = has_[a * old + b];
    }
  interactions_ = std::move(inter);
  has_ = std::move(has);
}

int MaterialTable::add(const Material& m) {
  if (m.name.empty()) throw std::invalid_argument("a material needs a name");
  for (const auto& other : materials_)
    if (other.name == m.name)
      throw std::invalid_argument("material '" + m.name + "' is defined twice");
  materials_.push_back(resolved(m));
  grow();
  return size() - 1;
}

void MaterialTable::set_interaction(int a, int b, const Interaction& c) {
  validate(c, materials_.at(a).name + "-" + materials_.at(b).name);
  const int n = size();
  interactions_[a * n + b] = interactions_[b * n + a] = c;
  has_[a * n + b] = has_[b * n + a] = 1;
}

int MaterialTable::index(std::string_view name) const {
  std::string known;
  for (int i = 0; i < size(); ++i) {
    if (materials_[i].name == name) return i;
    known += (i ? ", " : "") + materials_[i].name;
  }
  throw std::invalid_argument("unknown material '" + std::string(name) +
                              "' (defined: " + (known.empty() ? "none" : known) + ")");
}

const Interaction& MaterialTable::interaction(int a, int b) const {
  return interactions_.at(a * size() + b);
}

bool MaterialTable::has_interaction(int a, int b) const { return has_.at(a * size() + b) != 0; }

void MaterialTable::mix() {
  const int n = size();
  pairs_.assign(n * n, PairParams{});
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      if (!has_[a * n + b]) continue;  // checked where a contact between them can occur
      const Interaction& c = interactions_[a * n + b];
      pairs_[a * n + b] = make_pair_params(effective_youngs_modulus(materials_[a], materials_[b]),
                                           effective_shear_modulus(materials_[a], materials_[b]),
                                           c.restitution, c.static_friction, c.rolling_friction);
    }
}

}  // namespace dem
