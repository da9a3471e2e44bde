#include "clump/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace clump {
namespace {

// Eberly (2009), "Polyhedral Mass Properties (Revisited)", subexpressions of the face
// integrals of 1, x, x^2, x^3 and the mixed terms, per coordinate.
inline void subexpressions(double w0, double w1, double w2, double& f1, double& f2, double& f3,
                           double& g0, double& g1, double& g2) {
  const double temp0 = w0 + w1;
  f1 = temp0 + w2;
  const double temp1 = w0 * w0;
  const double temp2 = temp1 + w1 * temp0;
  f2 = temp2 + w2 * f1;
  f3 = w0 * temp1 + w1 * temp2 + w2 * f2;
  g0 = f2 + w0 * (f1 + w0);
  g1 = f2 + w1 * (f1 + w1);
  g2 = f2 + w2 * (f1 + w2);
}

}  // namespace

void compute_principal(MassProperties& mp) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(mp.inertia);
  mp.principal_moments = es.eigenvalues();
  mp.principal_axes = es.eigenvectors();
  if (mp.principal_axes.determinant() < 0) mp.principal_axes.col(2) *= -1.0;
}

MassProperties mesh_mass_properties(const TriMesh& mesh, double density) {
  if (mesh.F.rows() == 0 || mesh.V.rows() == 0)
    throw std::invalid_argument("mass properties: the mesh is empty");
  if (!(density > 0))
    throw std::invalid_argument("mass properties: density = " + std::to_string(density) +
                                "; must be > 0");
  const Eigen::RowVector3d shift = mesh.V.colwise().mean();
  double intg[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    const Eigen::RowVector3d p0 = mesh.V.row(mesh.F(t, 0)) - shift;
    const Eigen::RowVector3d p1 = mesh.V.row(mesh.F(t, 1)) - shift;
    const Eigen::RowVector3d p2 = mesh.V.row(mesh.F(t, 2)) - shift;
    const double x0 = p0[0], y0 = p0[1], z0 = p0[2];
    const double x1 = p1[0], y1 = p1[1], z1 = p1[2];
    const double x2 = p2[0], y2 = p2[1], z2 = p2[2];
    const double a1 = x1 - x0, b1 = y1 - y0, c1 = z1 - z0;
    const double a2 = x2 - x0, b2 = y2 - y0, c2 = z2 - z0;
    const double d0 = b1 * c2 - b2 * c1, d1 = a2 * c1 - a1 * c2, d2 = a1 * b2 - a2 * b1;
    double f1x, f2x, f3x, g0x, g1x, g2x, f1y, f2y, f3y, g0y, g1y, g2y, f1z, f2z, f3z, g0z, g1z, g2z;
    subexpressions(x0, x1, x2, f1x, f2x, f3x, g0x, g1x, g2x);
    subexpressions(y0, y1, y2, f1y, f2y, f3y, g0y, g1y, g2y);
    subexpressions(z0, z1, z2, f1z, f2z, f3z, g0z, g1z, g2z);
    intg[0] += d0 * f1x;
    intg[1] += d0 * f2x;
    intg[2] += d1 * f2y;
    intg[3] += d2 * f2z;
    intg[4] += d0 * f3x;
    intg[5] += d1 * f3y;
    intg[6] += d2 * f3z;
    intg[7] += d0 * (y0 * g0x + y1 * g1x + y2 * g2x);
    intg[8] += d1 * (z0 * g0y + z1 * g1y + z2 * g2y);
    intg[9] += d2 * (x0 * g0z + x1 * g1z + x2 * g2z);
  }
  const double mult[10] = {1.0 / 6,  1.0 / 24, 1.0 / 24,  1.0 / 24,  1.0 / 60,
                           1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
  for (int i = 0; i < 10; ++i) intg[i] *= mult[i];
  const double volume = intg[0];
  if (!(volume > 0))
    throw std::invalid_argument("mass properties: the mesh encloses volume " +
                                std::to_string(volume) + " <= 0 (open or inward-oriented surface)");
  MassProperties mp;
  mp.volume = volume;
  mp.mass = density * volume;
  const Eigen::Vector3d c(intg[1] / volume, intg[2] / volume, intg[3] / volume);
  // Second moments about the centre of mass (parallel axis theorem), unit density.
  const double xx = intg[4] - volume * c.x() * c.x();
  const double yy = intg[5] - volume * c.y() * c.y();
  const double zz = intg[6] - volume * c.z() * c.z();
  const double xy = intg[7] - volume * c.x() * c.y();
  const double yz = intg[8] - volume * c.y() * c.z();
  const double zx = intg[9] - volume * c.z() * c.x();
  Eigen::Matrix3d I;
  I << yy + zz, -xy, -zx, -xy, xx + zz, -yz, -zx, -yz, xx + yy;
  mp.inertia = density * I;
  mp.center_of_mass = c + shift.transpose();
  compute_principal(mp);
  return mp;
}

double wadell_sphericity(double volume, double area) {
  return std::cbrt(std::numbers::pi) * std::pow(6.0 * volume, 2.0 / 3.0) / area;
}

double equal_volume_diameter(double volume) { return std::cbrt(6.0 * volume / std::numbers::pi); }

}  // namespace clump
