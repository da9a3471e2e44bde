#include "clump/mesh_io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cctype>
#include <stdexcept>
#include <vector>

namespace clump {
namespace {

using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;

std::string lower_ext(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

TriMesh from_soup(const std::vector<Point>& pts, const std::vector<std::vector<std::size_t>>& polys,
                  const std::string& name) {
  TriMesh m;
  m.V.resize(pts.size(), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) m.V.row(i) << pts[i].x(), pts[i].y(), pts[i].z();
  std::vector<std::array<int, 3>> tris;
  for (const auto& p : polys) {
    if (p.size() < 3) continue;
    for (std::size_t k = 1; k + 1 < p.size(); ++k) {
      if (p[0] >= pts.size() || p[k] >= pts.size() || p[k + 1] >= pts.size())
        throw std::runtime_error(name + ": face refers to a missing vertex");
      tris.push_back({static_cast<int>(p[0]), static_cast<int>(p[k]), static_cast<int>(p[k + 1])});
    }
  }
  m.F.resize(tris.size(), 3);
  for (std::size_t t = 0; t < tris.size(); ++t) m.F.row(t) << tris[t][0], tris[t][1], tris[t][2];
  return m;
}

}  // namespace

TriMesh read_mesh_assimp(const std::filesystem::path& file) {
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw std::runtime_error(file.string() +
                             ": cannot read the mesh (assimp: " + importer.GetErrorString() + ")");
  TriMesh m;
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* am = scene->mMeshes[k];
    const int base = static_cast<int>(v.size());
    for (unsigned i = 0; i < am->mNumVertices; ++i)
      v.push_back({am->mVertices[i].x, am->mVertices[i].y, am->mVertices[i].z});
    for (unsigned t = 0; t < am->mNumFaces; ++t) {
      const aiFace& face = am->mFaces[t];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      f.push_back({base + int(face.mIndices[0]), base + int(face.mIndices[1]),
                   base + int(face.mIndices[2])});
    }
  }
  m.V.resize(v.size(), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.V.row(i) << v[i][0], v[i][1], v[i][2];
  m.F.resize(f.size(), 3);
  for (std::size_t t = 0; t < f.size(); ++t) m.F.row(t) << f[t][0], f[t][1], f[t][2];
  if (m.F.rows() == 0) return m;
  return weld_vertices(m);
}

TriMesh read_mesh(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw std::runtime_error(file.string() + ": no such mesh file");
  const std::string ext = lower_ext(file);
  if (ext == ".ply" || ext == ".obj" || ext == ".off") {
    std::vector<Point> pts;
    std::vector<std::vector<std::size_t>> polys;
    bool ok = false;
    try {
      ok = CGAL::IO::read_polygon_soup(file.string(), pts, polys, CGAL::parameters::verbose(false));
    } catch (const std::exception& e) {
      throw std::runtime_error(file.string() + ": cannot read the mesh: " + e.what());
    }
    if (!ok)
      throw std::runtime_error(file.string() + ": cannot read the mesh (not a valid " +
                               ext.substr(1) + " file)");
    TriMesh m = from_soup(pts, polys, file.string());
    if (m.F.rows() == 0) return m;
    return weld_vertices(m);
  }
  return read_mesh_assimp(file);
}

TriMesh load_mesh(const std::filesystem::path& file, const RepairOptions& options) {
  return validate_mesh(read_mesh(file), file.string(), options);
}

std::string encode_mesh(const TriMesh& mesh, const std::string& format) {
  std::string id = format == "stl" ? "stlb" : format == "ply" ? "plyb" : format;
  if (id != "stlb" && id != "stl" && id != "obj" && id != "plyb" && id != "stla")
    throw std::invalid_argument("encode_mesh: unknown format '" + format + "'");
  if (id == "stla") id = "stl";
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mMaterials = new aiMaterial*[1];
  scene.mMaterials[0] = new aiMaterial();
  scene.mNumMaterials = 1;
  scene.mMeshes = new aiMesh*[1];
  scene.mNumMeshes = 1;
  aiMesh* am = new aiMesh();
  scene.mMeshes[0] = am;
  am->mMaterialIndex = 0;
  am->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mRootNode->mNumMeshes = 1;
  am->mNumVertices = static_cast<unsigned>(mesh.V.rows());
  am->mVertices = new aiVector3D[am->mNumVertices];
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    am->mVertices[i] =
        aiVector3D(static_cast<ai_real>(mesh.V(i, 0)), static_cast<ai_real>(mesh.V(i, 1)),
                   static_cast<ai_real>(mesh.V(i, 2)));
  am->mNumFaces = static_cast<unsigned>(mesh.F.rows());
  am->mFaces = new aiFace[am->mNumFaces];
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    aiFace& f = am->mFaces[t];
    f.mNumIndices = 3;
    f.mIndices =
        new unsigned[3]{unsigned(mesh.F(t, 0)), unsigned(mesh.F(t, 1)), unsigned(mesh.F(t, 2))};
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, id);
  if (!blob)
    throw std::runtime_error(std::string("assimp cannot encode the mesh as ") + format + ": " +
                             exporter.GetErrorString());
  return std::string(static_cast<const char*>(blob->data), blob->size);
}

}  // namespace clump
