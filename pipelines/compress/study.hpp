#pragma once
/// \file The source study's published figures for its 2 kg, n = 0.4 confined compression test
/// (its simulation with the 60 mm indenter in the 120 mm drum): the points a run is set
/// beside when `analysis.compare_study` is on.

#include <vector>

namespace pipelines {

/// A (stress, value) point of the study.
struct StudyPoint {
  double stress = 0;  ///< [Pa]
  double value = 0;   ///< strain [-], a count, or a force [N]
};

struct StudyReference {
  const char* source;                 ///< how the report names it
  std::vector<StudyPoint> strain;     ///< strain at the study's four stresses [-]
  std::vector<StudyPoint> contacts;   ///< contacts in compression (EDEM count)
  std::vector<StudyPoint> max_force;  ///< largest contact force [N]
  /// Fig. 5 "force on particles": the largest force on a particle [N] (a sum of contact-force
  /// magnitudes by its growth with the load; docs/compress.md).
  std::vector<StudyPoint> particle_force;
  /// Fig. 7: the range of motion of the upper and the lower third of the bed [m].
  double motion_upper = 0, motion_lower = 0;
  double own_mean_error = 0;  ///< the study's own simulation-vs-lab mean E_R [-]
  double own_max_error = 0;   ///< and its maximum [-]
};

/// The study's figures: strain 0.046 / 0.078 / 0.122 / 0.173 at 0.1 / 1.1 / 1.78 / 3.7 MPa;
/// contacts 6628 -> 13571 and largest contact force 466 -> 4679 N from 0.1 to 3.7 MPa; its
/// own E_R against the lab, mean 0.11, max 0.18; force on particles 1290 -> 23,600 N (Fig. 5);
/// motion range 37.8 mm in the upper third, 4 mm in the lower (Fig. 7).
const StudyReference& source_study();

}  // namespace pipelines
