#pragma once
/// \file Serialising clump templates for other programs: the LIGGGHTS multisphere sphere file
/// and fix command, the x,y,z,r CSV EDEM imports, and a VTK
/// polydata of the sphere centres with their radii for viewing (ParaView: Glyph by radius).
/// Every function returns the file's text; writing (atomically) is the caller's. The gangue
/// JSON the DEM reads is core/clump_template.hpp's (core::template_to_json(to_record(t))).

#include <string>

#include "clump/clump_template.hpp"

namespace clump {

/// Sphere file for LIGGGHTS `particletemplate/multisphere ... spheres file F`: one
/// "x y z r" line per sphere [m], no header (LIGGGHTS reads bare numbers).
std::string template_to_liggghts_spheres(const ClumpTemplate& t);

/// The matching LIGGGHTS fix command, with the source surface's mass and inertia tensor
/// (keywords mass, inertia_tensor Ixx Ixy Ixz Iyy Iyz Izz, use_density) so that LIGGGHTS does
/// not estimate them by Monte Carlo. `sphere_file` is the name it refers to.
std::string template_to_liggghts_fix(const ClumpTemplate& t, const std::string& sphere_file);

/// "x,y,z,r" header then one row per sphere [m] (EDEM's multi-sphere import).
std::string template_to_csv(const ClumpTemplate& t);

/// Legacy VTK polydata: sphere centres as vertices with a "radius" point scalar [m].
std::string template_to_vtk(const ClumpTemplate& t);

/// Wavefront OBJ of the spheres as icospheres (for viewers without glyphs).
std::string template_to_obj(const ClumpTemplate& t, int subdivisions = 2);

}  // namespace clump
