#pragma once
// Helpers shared by the DEM tests: the source study's materials and small systems.
#include "dem/system.hpp"

namespace dem::testing {

/// Gangue (2700 kg/m^3, E = 15 GPa, nu = 0.19) and steel (7850, 193 GPa, 0.28).
inline MaterialTable study_materials(double e_pp = 0.16, double mu_pp = 0.44, double mur_pp = 0.05,
                                     double e_pw = 0.23, double mu_pw = 0.27,
                                     double mur_pw = 0.05) {
  MaterialTable t;
  const int g = t.add({"gangue", 2700.0, 15e9, 0.0, 0.19});
  const int s = t.add({"steel", 7850.0, 193e9, 0.0, 0.28});
  t.set_interaction(g, g, {e_pp, mu_pp, mur_pp});
  t.set_interaction(g, s, {e_pw, mu_pw, mur_pw});
  t.set_interaction(s, s, {0.5, 0.3, 0.0});
  return t;
}

inline Wall floor_plane(int material = 1) {
  Wall w;
  w.name = "floor";
  w.kind = WallKind::kPlane;
  w.material = material;
  w.point = {0, 0, 0};
  w.normal = {0, 0, 1};
  return w;
}

}  // namespace dem::testing
