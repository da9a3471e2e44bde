#pragma once
/// \file Materials, pairwise interaction coefficients and their mixing into a pair table.

#include <string>
#include <string_view>
#include <vector>

namespace dem {

/// Bulk elastic properties of one material. Give the Young's modulus or the shear modulus
/// (the other follows from G = E / (2 (1 + nu))); if both are given they must agree to 1 %.
struct Material {
  std::string name;
  double density = 0.0;         ///< rho [kg/m^3], > 0
  double youngs_modulus = 0.0;  ///< E [Pa], > 0 (0 = derive from shear_modulus)
  double shear_modulus = 0.0;   ///< G [Pa], > 0 (0 = derive from youngs_modulus)
  double poisson_ratio = 0.25;  ///< nu [-], in (-1, 0.5)
};

/// Resolves E and G of m (fills the one given as 0) and checks every field.
/// \throws std::invalid_argument naming the material, the field and its value.
Material resolved(const Material& m);

/// Coefficients of one material pair (particle-particle or particle-wall).
struct Interaction {
  double restitution = 0.5;       ///< e [-], in (0, 1]
  double static_friction = 0.5;   ///< mu_s [-], >= 0
  double rolling_friction = 0.0;  ///< mu_r [-], >= 0 (constant directional torque)
};

/// \throws std::invalid_argument naming `what` (e.g. "gangue-steel"), the field and its value.
void validate(const Interaction& c, std::string_view what);

/// Mixed parameters of a material pair, computed once before a run (DEM-Engine, LAMMPS).
struct PairParams {
  double e_star = 0.0;  ///< effective Young's modulus E* [Pa]
  double g_star = 0.0;  ///< effective shear modulus G* [Pa]
  double beta = 0.0;    ///< damping ratio ln e / sqrt(ln^2 e + pi^2) [-], <= 0
  double mu_s = 0.0;    ///< static (Coulomb) friction [-]
  double mu_r = 0.0;    ///< rolling friction [-]
  /// sqrt(S_t / S_n) = 2 sqrt(G* / E*): turns the normal damping factor into the tangential
  /// one without a second square root per contact.
  double stiffness_ratio_sqrt = 0.0;
};

/// Mixed parameters from effective moduli and the pair's coefficients.
PairParams make_pair_params(double e_star, double g_star, double restitution, double mu_s,
                            double mu_r);

/// E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)  (Johnson 1985, eq. 4.22).
double effective_youngs_modulus(const Material& a, const Material& b);
/// G* = 1 / (2 (2 - nu1)(1 + nu1)/E1 + 2 (2 - nu2)(1 + nu2)/E2)  (EDEM / LIGGGHTS Hertz-Mindlin).
double effective_shear_modulus(const Material& a, const Material& b);
/// beta(e) = ln e / sqrt(ln^2 e + pi^2) (EDEM theory reference; Tsuji et al. 1992). beta(1) = 0.
double damping_beta(double restitution);

/// All materials of a run with the interaction of every pair, mixed into a symmetric table.
class MaterialTable {
 public:
  /// Adds a material; returns its index. \throws std::invalid_argument (bad field, duplicate)
  int add(const Material& m);
  /// Sets the coefficients of the pair (a, b) (and (b, a)).
  void set_interaction(int a, int b, const Interaction& c);
  /// Index of a material by name. \throws std::invalid_argument listing the known names.
  int index(std::string_view name) const;
  int size() const { return static_cast<int>(materials_.size()); }
  const Material& material(int i) const { return materials_.at(i); }
  const Interaction& interaction(int a, int b) const;
  bool has_interaction(int a, int b) const;
  /// Mixed parameters of (a, b). \pre both set and interaction set (checked by mix()).
  const PairParams& pair(int a, int b) const { return pairs_[a * size() + b]; }
  /// Mixes every pair into the table. \throws std::invalid_argument for a pair whose
  /// interaction is missing, naming both materials.
  void mix();

 private:
  std::vector<Material> materials_;
  std::vector<Interaction> interactions_;
  std::vector<char> has_;
  std::vector<PairParams> pairs_;
  void grow();
};

}  // namespace dem
