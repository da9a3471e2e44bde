#include "clump/mesh.hpp"

#include <gtest/gtest.h>

#include "clump/parametric.hpp"
#include "test_util.hpp"

namespace clump {
namespace {

TEST(CheckMesh, ClosedBoxIsOk) {
  const MeshReport r = check_mesh(testing::box(1, 2, 3));
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(r.n_vertices, 8);
  EXPECT_NEAR(r.signed_volume, 6.0, 1e-12);
}

TEST(CheckMesh, FindsHolesFlipsAndNonManifoldEdges) {
  TriMesh open = testing::box(1, 1, 1);
  open.F.conservativeResize(11, 3);
  EXPECT_EQ(check_mesh(open).n_border_edges, 3);
  TriMesh flip = testing::box(1, 1, 1);
  std::swap(flip.F(0, 1), flip.F(0, 2));
  EXPECT_GT(check_mesh(flip).n_misoriented_edges, 0);
  TriMesh fin = testing::box(1, 1, 1);  // a fin: a third face on edge (0, 2)
  fin.V.conservativeResize(9, 3);
  fin.V.row(8) << 0.5, 0.5, -1;
  fin.F.conservativeResize(13, 3);
  fin.F.row(12) << 0, 2, 8;
  EXPECT_GT(check_mesh(fin).n_nonmanifold_edges, 0);
}

TEST(ValidateMesh, RefusesBadMeshesNamingThem) {
  TriMesh open = testing::box(1, 1, 1);
  open.F.conservativeResize(11, 3);
  try {
    validate_mesh(open, "rock_07.stl");
    FAIL() << "an open mesh was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rock_07.stl"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("open"), std::string::npos);
  }
  EXPECT_THROW(validate_mesh(TriMesh{}, "empty.stl"), std::invalid_argument);
  TriMesh two = testing::box(1, 1, 1);  // two separate boxes
  const TriMesh b2 =
      transformed(testing::box(1, 1, 1), Eigen::Matrix3d::Identity(), Eigen::Vector3d(-5, 0, 0), 1);
  two.V.conservativeResize(16, 3);
  two.V.bottomRows(8) = b2.V;
  two.F.conservativeResize(24, 3);
  two.F.bottomRows(12) = b2.F.array() + 8;
  EXPECT_THROW(validate_mesh(two, "two.stl"), std::invalid_argument);
}

TEST(ValidateMesh, FlipsAnInsideOutMeshAndWeldsDuplicates) {
  TriMesh m = testing::box(1, 1, 1);
  m.F.col(1).swap(m.F.col(2));
  const TriMesh v = validate_mesh(m, "inside_out");
  EXPECT_GT(check_mesh(v).signed_volume, 0);
  // Unwelded (STL-like) triangle soup becomes the same 8-vertex box.
  TriMesh soup;
  const TriMesh b = testing::box(1, 1, 1);
  soup.V.resize(36, 3);
  soup.F.resize(12, 3);
  for (int t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k) {
      soup.V.row(3 * t + k) = b.V.row(b.F(t, k));
      soup.F(t, k) = 3 * t + k;
    }
  EXPECT_EQ(validate_mesh(soup, "soup").V.rows(), 8);
}

TEST(ValidateMesh, RepairFillsAHoleAndReorients) {
  TriMesh s = make_icosphere(3);
  const double v0 = check_mesh(s).signed_volume;
  s.F.conservativeResize(s.F.rows() - 1, 3);  // one missing triangle
  std::swap(s.F(5, 1), s.F(5, 2));            // one flipped
  EXPECT_THROW(validate_mesh(s, "holey"), std::invalid_argument);
  RepairOptions ro;
  ro.repair = true;
  const TriMesh r = validate_mesh(s, "holey", ro);
  const MeshReport rep = check_mesh(r);
  EXPECT_TRUE(rep.ok()) << rep.describe();
  EXPECT_NEAR(rep.signed_volume / v0, 1.0, 1e-3);
}

}  // namespace
}  // namespace clump
