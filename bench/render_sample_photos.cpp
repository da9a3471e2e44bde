/// \file Renders the shipped sample "photographs" samples/photos/render_*.png: closed surfaces
/// (clump/'s parametric surfaces of the five shape classes and scanned stones) seen from above
/// as gravel scattered on a light board (NAME.png), the same particles laid in a row and seen
/// from the side (NAME_side.png, paired with the plan by left-to-right order as `gangue shape`
/// pairs them), and a printed black disc of known diameter in every plan view for the scale
/// (`shape.marker = "disc:D"`). Orthographic, z-buffered, flat-shaded from the face normals,
/// 2 x 2 supersampled. No licensed photographs of angular rock with a scale exist for the
/// project, hence renders; samples/photos/SOURCES.md says how they were made.
///
///   render_sample_photos MESH_DIR OUT_DIR
///
/// MESH_DIR holds ibois_stone_low_res_0.ply (metres) and ibois_stone_slab_A0.ply (mm)
/// (samples/meshes). Writes OUT_DIR/render_NN.png, render_NN_side.png and
/// render_truth.csv (per particle: photo, rendered class or mesh, L, I, S [mm], plan centroid
/// [px]). Deterministic: SplitMix64 with a fixed seed.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "clump/mass_properties.hpp"
#include "clump/mesh_io.hpp"
#include "clump/parametric.hpp"
#include "shape/image.hpp"

namespace {

namespace fs = std::filesystem;

constexpr double kMmPerPx = 0.3;          ///< scale of every render [mm/px]
constexpr double kMarkerDiameterMm = 25;  ///< the printed disc [mm]
constexpr int kSuper = 2;                 ///< supersampling per axis
constexpr int kPhotos = 4;
constexpr std::uint64_t kSeed = 20261219;

/// SplitMix64 (Steele et al. 2014): the same numbers on every platform.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
};

/// A particle ready to draw: vertices [mm] in its resting frame (L along x, I along y, S along
/// z, centred on its bounding box), and what it is.
struct Body {
  std::string what;  ///< class name, or "mesh:FILE"
  clump::TriMesh mesh;
  double L = 0, I = 0, S = 0;  ///< bounding-box extents [mm]
};

Eigen::Vector3d extents(const Eigen::MatrixXd& V) {
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).transpose();
}

void centre_on_box(Eigen::MatrixXd& V) {
  const Eigen::RowVector3d c = 0.5 * (V.colwise().maxCoeff() + V.colwise().minCoeff());
  V.rowwise() -= c;
}

/// A scanned mesh turned to rest on its largest face (longest principal axis along x,
/// shortest vertical) and scaled so that its y extent (the sieve size I) is sieve_mm.
Body mesh_body(const clump::TriMesh& raw, const std::string& name, double sieve_mm) {
  const clump::MassProperties mp = clump::mesh_mass_properties(raw);
  // Ascending moments: the first principal axis is the longest dimension.
  Eigen::MatrixXd V = (raw.V.rowwise() - mp.center_of_mass.transpose()) * mp.principal_axes;
  centre_on_box(V);
  V *= sieve_mm / extents(V).y();
  Body b{"mesh:" + name, {V, raw.F}, 0, 0, 0};
  const Eigen::Vector3d e = extents(V);
  b.L = e.x(), b.I = e.y(), b.S = e.z();
  return b;
}

Body parametric_body(clump::ShapeClass c, double L, double I, double S) {
  clump::ParametricOptions po;
  clump::TriMesh m = clump::make_parametric_mesh(c, L, I, S, po);
  centre_on_box(m.V);
  const Eigen::Vector3d e = extents(m.V);
  return {clump::to_string(c), m, e.x(), e.y(), e.z()};
}

/// A supersampled canvas: depth buffer, shade and which particle (0 = background, -1 marker).
struct Canvas {
  int w, h;
  std::vector<double> depth;
  std::vector<float> shade;
  std::vector<int> owner;
  Canvas(int w_, int h_)
      : w(w_),
        h(h_),
        depth(std::size_t(w_) * h_, -std::numeric_limits<double>::infinity()),
        shade(std::size_t(w_) * h_, 0.f),
        owner(std::size_t(w_) * h_, 0) {}
};

/// Draws the mesh projected on (u, v) = rows of P applied to each vertex [mm] -> canvas px,
/// depth = the third row (larger is nearer the camera).
void draw_mesh(Canvas& cv, const clump::TriMesh& m, const Eigen::Matrix3d& P, double ox_px,
               double oy_px, int owner) {
  const double s = kSuper / kMmPerPx;
  const Eigen::Vector3d light = Eigen::Vector3d(-0.35, -0.45, 0.82).normalized();
  Eigen::MatrixXd Q = m.V * P.transpose();  // columns: u, v, depth [mm]
  for (int f = 0; f < m.F.rows(); ++f) {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = Q.row(m.F(f, k)).transpose();
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    if (n.z() <= 0 || n.norm() == 0) continue;  // facing away from the camera
    // Image y runs down; v up.
    double x[3], y[3];
    for (int k = 0; k < 3; ++k)
      x[k] = ox_px * kSuper + p[k].x() * s, y[k] = oy_px * kSuper - p[k].y() * s;
    const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (area == 0) continue;
    const float sh = static_cast<float>(0.45 + 0.55 * std::max(0.0, n.normalized().dot(light)));
    const int x0 = std::max(0, int(std::floor(std::min({x[0], x[1], x[2]}))));
    const int x1 = std::min(cv.w - 1, int(std::ceil(std::max({x[0], x[1], x[2]}))));
    const int y0 = std::max(0, int(std::floor(std::min({y[0], y[1], y[2]}))));
    const int y1 = std::min(cv.h - 1, int(std::ceil(std::max({y[0], y[1], y[2]}))));
    for (int yy = y0; yy <= y1; ++yy)
      for (int xx = x0; xx <= x1; ++xx) {
        const double px = xx + 0.5, py = yy + 0.5;
        const double w0 = ((x[1] - px) * (y[2] - py) - (x[2] - px) * (y[1] - py)) / area;
        const double w1 = ((x[2] - px) * (y[0] - py) - (x[0] - px) * (y[2] - py)) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double d = w0 * p[0].z() + w1 * p[1].z() + w2 * p[2].z();
        const std::size_t i = std::size_t(yy) * cv.w + xx;
        if (d > cv.depth[i]) cv.depth[i] = d, cv.shade[i] = sh, cv.owner[i] = owner;
      }
  }
}

/// Averages the canvas down to a grey photo (grey keeps the shipped PNGs small): dark grains
/// (shaded), a black disc, a light board.
shape::Image to_photo(const Canvas& cv) {
  shape::Image im{cv.w / kSuper, cv.h / kSuper, 1, {}};
  im.data.assign(std::size_t(im.width) * im.height, 0);
  const double board = 214, grain = 88, disc = 24;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      double sum = 0;
      for (int j = 0; j < kSuper; ++j)
        for (int i = 0; i < kSuper; ++i) {
          const std::size_t k = std::size_t(y * kSuper + j) * cv.w + (x * kSuper + i);
          sum += cv.owner[k] == 0 ? board : cv.owner[k] < 0 ? disc : grain * cv.shade[k];
        }
      im.data[std::size_t(y) * im.width + x] =
          static_cast<std::uint8_t>(std::lround(sum / (kSuper * kSuper)));
    }
  return im;
}

void write_png(const shape::Image& im, const fs::path& file) {
  const std::vector<std::uint8_t> bytes = shape::encode_png(im);
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

/// The particles of photo k: two of each class, sieve sizes spread over 10-40 mm, and the two
/// scanned stones.
std::vector<Body> photo_bodies(int k, Rng& rng, const clump::TriMesh& stone,
                               const clump::TriMesh& slab) {
  std::vector<Body> out;
  for (int c = 0; c < core::kNumShapeClasses; ++c)
    for (int j = 0; j < 2; ++j) {
      // 8 sizes per class over the 4 photos, 11-38 mm, in shuffled order.
      const int slot = (2 * k + j + 3 * c) % 8;
      const double I = 11 + slot * 3.8 + rng.uniform(-0.8, 0.8);
      const auto cls = core::kShapeClasses[std::size_t(c)];
      // I/L and S/I ranges per class (core order), inside the classifier's ramps
      // (shape/classify.hpp): {I/L low, high, S/I low, high}.
      constexpr double kRange[core::kNumShapeClasses][4] = {{0.62, 0.85, 0.7, 0.9},   // ellipsoid
                                                            {0.62, 0.85, 0.7, 0.95},  // cone
                                                            {0.6, 0.85, 0.22, 0.34},  // sheet
                                                            {0.65, 0.88, 0.7, 0.95},  // prism
                                                            {0.28, 0.4, 0.88, 1.0}};  // cylinder
      const double* r = kRange[static_cast<int>(cls)];
      const double il = rng.uniform(r[0], r[1]);
      const double si = rng.uniform(r[2], r[3]);
      out.push_back(parametric_body(cls, I / il, I, I * si));
    }
  out.push_back(mesh_body(stone, "ibois_stone_low_res_0.ply", 14 + 6 * k + rng.uniform(-1, 1)));
  out.push_back(mesh_body(slab, "ibois_stone_slab_A0.ply", 33 - 5 * k + rng.uniform(-1, 1)));
  return out;
}

Eigen::Matrix3d rot_z(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return r;
}

struct Placed {
  double x_px, y_px, angle, radius_px;
};

/// Renders photo k; appends its truth rows.
void render_photo(int k, const std::vector<Body>& bodies, Rng& rng, const fs::path& out_dir,
                  std::ostream& truth) {
  const int W = 1100, H = 800;
  const double margin_px = 14;
  const double marker_r_px = 0.5 * kMarkerDiameterMm / kMmPerPx;
  for (int attempt = 0;; ++attempt) {
    if (attempt > 500) throw std::runtime_error("photo " + std::to_string(k) + ": cannot place");
    // Scatter: bounding circles apart by a margin (not touching), inside the border.
    std::vector<Placed> placed;
    placed.push_back({W - marker_r_px - 40, H - marker_r_px - 40, 0, marker_r_px});
    bool ok = true;
    for (const Body& b : bodies) {
      const double r = 0.5 * std::hypot(b.L, b.I) / kMmPerPx;
      bool put = false;
      for (int t = 0; t < 2000 && !put; ++t) {
        Placed p{rng.uniform(r + 20, W - r - 20), rng.uniform(r + 20, H - r - 20),
                 rng.uniform(0, 2 * std::numbers::pi), r};
        put = std::all_of(placed.begin(), placed.end(), [&](const Placed& q) {
          return std::hypot(p.x_px - q.x_px, p.y_px - q.y_px) >
                 p.radius_px + q.radius_px + margin_px;
        });
        if (put) placed.push_back(p);
      }
      if (!put) {
        ok = false;
        break;
      }
    }
    if (!ok) continue;
    Canvas plan(W * kSuper, H * kSuper);
    {
      // The marker: a flat printed disc, unshaded.
      const Placed& m = placed[0];
      for (int y = 0; y < plan.h; ++y)
        for (int x = 0; x < plan.w; ++x)
          if (std::hypot((x + 0.5) / kSuper - m.x_px, (y + 0.5) / kSuper - m.y_px) <= m.radius_px)
            plan.owner[std::size_t(y) * plan.w + x] = -1;
    }
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const Placed& p = placed[i + 1];
      draw_mesh(plan, bodies[i].mesh, rot_z(p.angle), p.x_px, p.y_px, int(i) + 1);
    }
    // Plan centroids as gangue shape will see them; the side row keeps their x order, so no
    // two may be within a few pixels in x.
    std::vector<double> cx(bodies.size(), 0), cy(bodies.size(), 0), n(bodies.size(), 0);
    for (int y = 0; y < plan.h; ++y)
      for (int x = 0; x < plan.w; ++x)
        if (const int o = plan.owner[std::size_t(y) * plan.w + x]; o > 0)
          cx[o - 1] += (x + 0.5) / kSuper - 0.5, cy[o - 1] += (y + 0.5) / kSuper - 0.5,
              n[o - 1] += 1;
    std::vector<std::size_t> order(bodies.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i, cx[i] /= n[i], cy[i] /= n[i];
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return cx[a] < cx[b]; });
    bool distinct = true;
    for (std::size_t i = 1; i < order.size(); ++i)
      distinct = distinct && cx[order[i]] - cx[order[i - 1]] > 6;
    if (!distinct) continue;

    // Side view: the same particles left to right in plan order, resting on a line, seen along
    // their I axis (their L x S silhouette).
    double row_px = 40;
    std::vector<double> at(bodies.size());
    for (std::size_t j : order) {
      at[j] = row_px + 0.5 * bodies[j].L / kMmPerPx;
      row_px += bodies[j].L / kMmPerPx + 30;
    }
    double s_max = 0;
    for (const Body& b : bodies) s_max = std::max(s_max, b.S);
    const int SW = int(std::ceil(row_px + 10)), SH = int(std::ceil(s_max / kMmPerPx + 80));
    Canvas side(SW * kSuper, SH * kSuper);
    Eigen::Matrix3d view;  // u = x, v = z, depth = -y (camera on the -y side)
    view << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    for (std::size_t j = 0; j < bodies.size(); ++j) {
      const double half_s_px = 0.5 * bodies[j].S / kMmPerPx;
      draw_mesh(side, bodies[j].mesh, view, at[j], SH - 40 - half_s_px, int(j) + 1);
    }
    char name[32];
    std::snprintf(name, sizeof name, "render_%02d", k + 1);
    write_png(to_photo(plan), out_dir / (std::string(name) + ".png"));
    write_png(to_photo(side), out_dir / (std::string(name) + "_side.png"));
    for (std::size_t j : order)
      truth << name << ".png," << bodies[j].what << ',' << bodies[j].L << ',' << bodies[j].I << ','
            << bodies[j].S << ',' << cx[j] << ',' << cy[j] << '\n';
    return;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc != 3) {
      std::cerr << "usage: render_sample_photos MESH_DIR OUT_DIR\n";
      return 2;
    }
    const fs::path mesh_dir = argv[1], out_dir = argv[2];
    clump::TriMesh stone = clump::read_mesh(mesh_dir / "ibois_stone_low_res_0.ply");
    clump::TriMesh slab = clump::read_mesh(mesh_dir / "ibois_stone_slab_A0.ply");
    fs::create_directories(out_dir);
    std::ofstream truth(out_dir / "render_truth.csv");
    truth << std::setprecision(4) << "photo,rendered,L_mm,I_mm,S_mm,centroid_x_px,centroid_y_px\n";
    Rng rng{kSeed};
    for (int k = 0; k < kPhotos; ++k)
      render_photo(k, photo_bodies(k, rng, stone, slab), rng, out_dir, truth);
    std::cout << "wrote " << kPhotos << " plan and side renders to " << out_dir.string() << " ("
              << kMmPerPx << " mm/px, disc marker " << kMarkerDiameterMm << " mm)\n";
    return 0;
  } catch (const std::invalid_argument& e) {
    std::cerr << "render_sample_photos: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "render_sample_photos: " << e.what() << '\n';
    return 1;
  }
}
