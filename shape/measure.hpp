#pragma once
/// \file Everything measured on one particle (indices and the three descriptor families), the
/// side-view measurements, plan/side pairing, and the one conversion from pixels to metres.

#include <vector>

#include "shape/fourier_descriptors.hpp"
#include "shape/indices.hpp"
#include "shape/segment.hpp"

namespace shape {

/// Indices and descriptors of one plan-view particle, in pixels.
struct ParticleMeasurement {
  ShapeIndices indices_px;       ///< lengths [px], areas [px^2]
  ComplexDescriptors complex;    ///< Bowman et al. (2001), 128 points
  RadialDescriptors radial;      ///< Mollon & Zhao (2012), 128 rays
  EllipticDescriptors elliptic;  ///< Kuhl & Giardina (1982), 10 harmonics
};

/// Measures a detected particle (inscribed radius from its mask); thickness_px > 0 sets S.
/// \throws std::invalid_argument for a degenerate outline.
ParticleMeasurement measure_particle(const DetectedParticle& p, double thickness_px = 0,
                                     int n_fourier = 128);

/// What a side view (camera horizontal, particle resting on the support) gives.
struct SideView {
  double height_px = 0;       ///< vertical extent = thickness S [px]
  double length_px = 0;       ///< horizontal extent [px]
  double rectangularity = 0;  ///< A / (L I) of the side silhouette [-]
  double centroid_x_px = 0;   ///< for pairing with the plan view [px]
};
SideView measure_side_view(const Outline& side_outline_px);

/// Pairs side-view particles with plan-view ones of the same photo pair: particles laid in a
/// row keep their left-to-right order in both views, so the k-th plan particle by centroid x
/// is the k-th side particle. Returns, per plan particle, the side index.
/// \throws std::invalid_argument naming both counts when they differ.
std::vector<int> pair_by_x_order(const std::vector<double>& plan_x,
                                 const std::vector<double>& side_x);

/// The one named conversion from pixels to metres: scales every length of `px` by
/// metres_per_px and every area by its square (dimensionless indices unchanged).
ShapeIndices to_metres(const ShapeIndices& px, double metres_per_px);

}  // namespace shape
