#pragma once
/// \file Serialising clump templates for other programs: the LIGGGHTS multisphere sphere file
/// and fix command, the x,y,z,r CSV EDEM imports, and a VTK
/// polydata of the sphere centres with their radii for viewing (ParaView: Glyph by radius).
/// Every function returns the file's text; writing (atomically) is the caller's. The gangue
/// JSON the DEM reads is core/clump_template.hpp's (core::template_to_json(to_record(t))).

#include <string>
#include <vector>

#include "clump/clump_template.hpp"

namespace clump {

/// Sphere file for LIGGGHTS `particletemplate/multisphere ... spheres file F`: one
/// "x y z r" line per sphere [m], no header (LIGGGHTS reads bare numbers).
std::string template_to_liggghts_spheres(const ClumpTemplate& t);

/// Where one template sits among others in LIGGGHTS: each `particletemplate/multisphere` of a
/// run needs its own multisphere `type` and its own random seed (LIGGGHTS stops on "random seeds
/// ... must be different" and "multisphere template types have to be unique").
struct LiggghtsTemplateId {
  int type = 1;               ///< multisphere template type, >= 1, unique in a run
  long long seed = 15485863;  ///< random seed: a prime > 10000, distinct in a run
  int atom_type = 1;          ///< LIGGGHTS atom type of the spheres (their material), >= 1
};

/// The `n` primes from the first one >= `from` on (LIGGGHTS seeds: primes > 10000).
/// \pre from > 10000, n >= 0
std::vector<long long> liggghts_seeds(long long from, int n);

/// The matching LIGGGHTS fix command, with the source surface's mass and inertia tensor
/// (keywords mass, inertia_tensor Ixx Ixy Ixz Iyy Iyz Izz, use_density) so that LIGGGHTS does
/// not estimate them by Monte Carlo, and the template's material density [kg/m^3]. The fix is
/// named `pts_<name>`. `sphere_file` is the name it refers to.
/// \throws std::invalid_argument for a type or atom type < 1 or a seed that is not a prime > 10000
std::string template_to_liggghts_fix(const ClumpTemplate& t, const std::string& sphere_file,
                                     const LiggghtsTemplateId& id = {});

/// One template of a LIGGGHTS template set.
struct LiggghtsSetMember {
  const ClumpTemplate* t = nullptr;  ///< the template (not owned)
  std::string sphere_file;           ///< its sphere file, as the set file refers to it
  double number_share = 1;           ///< its share of the particles by number (any scale), >= 0
};

/// One file defining a whole template set for LIGGGHTS: a `particletemplate/multisphere` per
/// member (types 1..N, distinct prime seeds from `first_seed` on), then `fix pdd_gangue all
/// particledistribution/discrete` drawing them by mass fraction, as LIGGGHTS counts its weights:
/// w_k = n_k m_k / sum_j n_j m_j for number shares n_k and template masses m_k. Ready to
/// `include` before an insertion fix (`distributiontemplate pdd_gangue`); its last seed + 2
/// onward is free for that fix.
/// \throws std::invalid_argument for no member, a null template, a negative share, or shares
///         whose mass sum is 0
std::string liggghts_template_set(const std::vector<LiggghtsSetMember>& members,
                                  long long first_seed = 15485863, int atom_type = 1);

/// EDEM's multi-sphere import (EDEM Creator, "Import from CSV" of a particle's surfaces): a
/// header "x,y,z,r" then one row per sphere: centre x, y, z and radius, in metres, in the
/// body frame (origin at the template's centre of mass). Mass and inertia are set in EDEM.
std::string template_to_csv(const ClumpTemplate& t);

/// Legacy VTK polydata: sphere centres as vertices with a "radius" point scalar [m].
std::string template_to_vtk(const ClumpTemplate& t);

/// Wavefront OBJ of the spheres as icospheres (for viewers without glyphs).
std::string template_to_obj(const ClumpTemplate& t, int subdivisions = 2);

}  // namespace clump
