#pragma once
/// \file Time-history writers for a DEM run: body states, contacts and wall forces as CSV.

#include <ostream>

#include "dem/system.hpp"

namespace pipelines {

/// Header and rows of bodies.csv: time, body, position [m], velocity [m/s], angular
/// velocity [rad/s], orientation quaternion.
void write_bodies_header(std::ostream& out);
void write_bodies_rows(std::ostream& out, const dem::System& sys);
/// Header and rows of contacts.csv: time, bodies (or wall), overlap [m], normal and
/// tangential force magnitude [N], force vector on body_i [N], contact point [m].
void write_contacts_header(std::ostream& out);
void write_contacts_rows(std::ostream& out, const dem::System& sys);
/// Header and rows of walls.csv: time, wall, position [m], force of the particles on it [N].
void write_walls_header(std::ostream& out);
void write_walls_rows(std::ostream& out, const dem::System& sys);

}  // namespace pipelines
