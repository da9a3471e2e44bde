#include "clump/mesh_io.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace clump {
namespace {

using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;

std::string lower_ext(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  if (!e.empty()) e.erase(0, 1);  // no dot
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

void check_finite(const TriMesh& m, const std::string& name) {
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (!m.V.row(i).allFinite())
      throw std::runtime_error(name + ": vertex " + std::to_string(i) +
                               " has a non-finite coordinate (nan or inf)");
}

TriMesh from_soup(const std::vector<Point>& pts, const std::vector<std::vector<std::size_t>>& polys,
                  const std::string& name) {
  TriMesh m;
  m.V.resize(pts.size(), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) m.V.row(i) << pts[i].x(), pts[i].y(), pts[i].z();
  check_finite(m, name);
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
  if (m.F.rows() == 0) return m;
  return weld_vertices(m);
}

bool is_cgal_format(const std::string& ext) { return ext == "ply" || ext == "obj" || ext == "off"; }

// PLY and OFF have our own readers: CGAL 5.5's trust their headers (they resize arrays to the
// declared counts, index a PLY element before checking one exists, cast out-of-range numbers to
// size_t), so a corrupt file of a few bytes could crash or exhaust memory (found by fuzzing,
// tests/fuzz/fuzz_mesh.cpp). These allocate only as data is actually read, and name the file
// and line of what is wrong. Both keep coordinates in double.

using Soup = std::pair<std::vector<Point>, std::vector<std::vector<std::size_t>>>;

[[noreturn]] void bad(const std::string& name, const std::string& what) {
  throw std::runtime_error(name + ": cannot read the mesh: " + what);
}

bool parse_double(const std::string& tok, double& v) {
  if (tok.empty()) return false;
  char* end = nullptr;
  v = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() + tok.size();
}

/// A vertex index given as text or a number: integral, >= 0 and < n_vertices.
std::size_t vertex_index(double v, std::size_t n_vertices, const std::string& name,
                         const std::string& where) {
  if (!(v >= 0 && v < static_cast<double>(n_vertices)) || v != std::floor(v))
    bad(name, where + ": vertex index " + std::to_string(v) + " is not one of the " +
                  std::to_string(n_vertices) + " vertices");
  return static_cast<std::size_t>(v);
}

// --- OFF (ASCII) --------------------------------------------------------------------------

/// Next line with its comment removed that holds anything; false at the end of the stream.
bool off_line(std::istream& in, std::vector<std::string>& tokens, long& line_no) {
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    tokens.clear();
    for (std::string t; ls >> t;) tokens.push_back(t);
    if (!tokens.empty()) return true;
  }
  return false;
}

Soup read_off(std::istream& in, const std::string& name) {
  Soup soup;
  std::vector<std::string> tok;
  long line = 0;
  if (!off_line(in, tok, line)) bad(name, "empty file");
  const std::string key = tok[0];
  if (key.size() < 3 || key.compare(key.size() - 3, 3, "OFF") != 0)
    bad(name, "not an OFF file (it does not start with OFF)");
  std::size_t at = 1;
  if (key.find('n') != std::string::npos) {  // nOFF: a dimension follows; only 3 is a solid
    if (at >= tok.size() && !off_line(in, tok, line)) bad(name, "no dimension after nOFF");
    if (at >= tok.size()) at = 0;
    if (tok[at] != "3") bad(name, "line " + std::to_string(line) + ": only 3-D nOFF is read");
    ++at;
  }
  if (at < tok.size() && tok[at] == "BINARY")
    bad(name, "binary OFF is not read; convert the mesh to PLY or STL");
  if (at >= tok.size()) {
    if (!off_line(in, tok, line)) bad(name, "no vertex and face counts");
    at = 0;
  }
  const bool homogeneous = key.find('4') != std::string::npos;
  double nv_d = 0, nf_d = 0;
  if (tok.size() < at + 2 || !parse_double(tok[at], nv_d) || !parse_double(tok[at + 1], nf_d) ||
      !(nv_d >= 0 && nv_d <= 1e12 && nv_d == std::floor(nv_d)) ||
      !(nf_d >= 0 && nf_d <= 1e12 && nf_d == std::floor(nf_d)))
    bad(name, "line " + std::to_string(line) + ": expected 'VERTICES FACES EDGES' counts");
  const auto nv = static_cast<std::size_t>(nv_d), nf = static_cast<std::size_t>(nf_d);
  for (std::size_t i = 0; i < nv; ++i) {
    if (!off_line(in, tok, line))
      bad(name,
          "the file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    double x[4] = {0, 0, 0, 1};
    const std::size_t need = homogeneous ? 4 : 3;
    for (std::size_t c = 0; c < need; ++c)
      if (c >= tok.size() || !parse_double(tok[c], x[c]))
        bad(name, "line " + std::to_string(line) + ": expected a vertex 'x y z'");
    if (homogeneous && x[3] == 0)
      bad(name, "line " + std::to_string(line) + ": homogeneous vertex with w = 0");
    soup.first.emplace_back(x[0] / x[3], x[1] / x[3], x[2] / x[3]);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    if (!off_line(in, tok, line))
      bad(name,
          "the file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    double k_d = 0;
    if (!parse_double(tok[0], k_d) || !(k_d >= 0) || k_d != std::floor(k_d) ||
        k_d > static_cast<double>(tok.size() - 1))
      bad(name, "line " + std::to_string(line) + ": expected a face 'N i1 ... iN'");
    std::vector<std::size_t> poly;
    for (std::size_t c = 1; c <= static_cast<std::size_t>(k_d); ++c) {
      double v = 0;
      if (!parse_double(tok[c], v))
        bad(name, "line " + std::to_string(line) + ": '" + tok[c] + "' is not a vertex index");
      poly.push_back(vertex_index(v, nv, name, "line " + std::to_string(line)));
    }
    soup.second.push_back(std::move(poly));
  }
  return soup;
}

// --- PLY (ASCII and binary) ---------------------------------------------------------------

enum class PlyFormat { kAscii, kLittle, kBig };

struct PlyProperty {
  std::string name;
  int size = 0;        ///< bytes of the value (the items of a list)
  char kind = 'i';     ///< 'i' signed, 'u' unsigned, 'f' floating
  int count_size = 0;  ///< > 0: a list whose length has this many bytes (unsigned)
  char count_kind = 'u';
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

bool ply_type(const std::string& t, int& size, char& kind) {
  static const std::map<std::string, std::pair<int, char>> kTypes = {
      {"char", {1, 'i'}},  {"int8", {1, 'i'}},    {"uchar", {1, 'u'}},  {"uint8", {1, 'u'}},
      {"short", {2, 'i'}}, {"int16", {2, 'i'}},   {"ushort", {2, 'u'}}, {"uint16", {2, 'u'}},
      {"int", {4, 'i'}},   {"int32", {4, 'i'}},   {"uint", {4, 'u'}},   {"uint32", {4, 'u'}},
      {"float", {4, 'f'}}, {"float32", {4, 'f'}}, {"double", {8, 'f'}}, {"float64", {8, 'f'}}};
  const auto it = kTypes.find(t);
  if (it == kTypes.end()) return false;
  size = it->second.first;
  kind = it->second.second;
  return true;
}

template <class T>
double load(const unsigned char* b) {
  T x;
  std::memcpy(&x, b, sizeof x);
  return static_cast<double>(x);
}

/// Reads one value of the given type; false at the end of the data or on a bad token.
bool ply_value(std::istream& in, PlyFormat format, int size, char kind, double& v) {
  if (format == PlyFormat::kAscii) {
    std::string t;
    return static_cast<bool>(in >> t) && parse_double(t, v);
  }
  unsigned char b[8];
  if (!in.read(reinterpret_cast<char*>(b), size)) return false;
  if (format == PlyFormat::kBig) std::reverse(b, b + size);  // to the host's little-endian
  if (kind == 'f')
    v = size == 4 ? load<float>(b) : load<double>(b);
  else if (kind == 'u')
    v = size == 1 ? b[0] : size == 2 ? load<std::uint16_t>(b) : load<std::uint32_t>(b);
  else
    v = size == 1   ? load<std::int8_t>(b)
        : size == 2 ? load<std::int16_t>(b)
                    : load<std::int32_t>(b);
  return true;
}

Soup read_ply(std::istream& in, const std::string& name) {
  static_assert(std::endian::native == std::endian::little,
                "binary PLY assumes a little-endian host");
  std::string line;
  long n = 0;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0)
    bad(name, "not a PLY file (it does not start with 'ply')");
  PlyFormat format = PlyFormat::kAscii;
  bool have_format = false, ended = false;
  std::vector<PlyElement> elements;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    const std::string where = "header line " + std::to_string(n + 1);
    if (word == "end_header") {
      ended = true;
      break;
    }
    if (word == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii")
        format = PlyFormat::kAscii;
      else if (f == "binary_little_endian")
        format = PlyFormat::kLittle;
      else if (f == "binary_big_endian")
        format = PlyFormat::kBig;
      else
        bad(name, where + ": unknown format '" + f + "'");
      have_format = true;
    } else if (word == "element") {
      PlyElement e;
      std::string count;
      ls >> e.name >> count;
      double c = 0;
      if (e.name.empty() || !parse_double(count, c) || !(c >= 0 && c <= 1e15) || c != std::floor(c))
        bad(name, where + ": expected 'element NAME COUNT', got '" + line + "'");
      e.count = static_cast<unsigned long long>(c);
      elements.push_back(std::move(e));
    } else if (word == "property") {
      if (elements.empty()) bad(name, where + ": a property before any element");
      PlyProperty p;
      std::string type;
      ls >> type;
      if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type >> p.name;
        if (!ply_type(count_type, p.count_size, p.count_kind) || p.count_kind == 'f' ||
            !ply_type(item_type, p.size, p.kind) || p.name.empty())
          bad(name, where + ": expected 'property list COUNT_TYPE TYPE NAME', got '" + line + "'");
      } else {
        ls >> p.name;
        if (!ply_type(type, p.size, p.kind) || p.name.empty())
          bad(name, where + ": expected 'property TYPE NAME', got '" + line + "'");
      }
      elements.back().properties.push_back(p);
    } else if (word != "comment" && word != "obj_info" && !word.empty()) {
      bad(name, where + ": unknown header keyword '" + word + "'");
    }
  }
  if (!ended) bad(name, "the PLY header has no end_header");
  if (!have_format) bad(name, "the PLY header has no format line");

  Soup soup;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex" || e.name == "vertices";
    const bool is_face = e.name == "face" || e.name == "faces";
    for (unsigned long long item = 0; item < e.count; ++item) {
      double xyz[3] = {0, 0, 0};
      std::vector<std::size_t> poly;
      for (const PlyProperty& p : e.properties) {
        const auto where = [&] { return e.name + " " + std::to_string(item); };
        if (p.count_size > 0) {
          double len = 0;
          if (!ply_value(in, format, p.count_size, p.count_kind, len) || !(len >= 0) ||
              len != std::floor(len))
            bad(name, where() + ": bad or missing list length (truncated file?)");
          const bool indices = is_face && (p.name == "vertex_indices" || p.name == "vertex_index");
          // Each value is read before it is stored: memory grows with the data, not the count.
          for (double k = 0; k < len; ++k) {
            double v = 0;
            if (!ply_value(in, format, p.size, p.kind, v))
              bad(name, where() + ": the list ends early (truncated file?)");
            if (indices) poly.push_back(vertex_index(v, soup.first.size(), name, where()));
          }
        } else {
          double v = 0;
          if (!ply_value(in, format, p.size, p.kind, v))
            bad(name, where() + ": the data ends early (truncated file?)");
          if (is_vertex && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z')
            xyz[p.name[0] - 'x'] = v;
        }
      }
      if (is_vertex) soup.first.emplace_back(xyz[0], xyz[1], xyz[2]);
      if (is_face) soup.second.push_back(std::move(poly));
    }
  }
  return soup;
}

/// PLY and OFF through our readers, OBJ through CGAL's (double coordinates). `ext` without the
/// dot. The stream is opened in binary mode for PLY (binary PLY).
TriMesh read_soup(std::istream& in, const std::string& ext, const std::string& name) {
  Soup soup;
  if (ext == "ply") {
    soup = read_ply(in, name);
  } else if (ext == "off") {
    soup = read_off(in, name);
  } else {
    bool ok = false;
    try {
      CGAL::IO::set_mode(in, CGAL::IO::ASCII);
      ok = CGAL::IO::read_OBJ(in, soup.first, soup.second, CGAL::parameters::verbose(false));
    } catch (const std::exception& e) {
      bad(name, e.what());
    }
    if (!ok && !soup.first.empty() && soup.second.empty())
      throw std::runtime_error(name + ": empty mesh (no triangles): " +
                               std::to_string(soup.first.size()) + " vertices and no faces");
    if (!ok) throw std::runtime_error(name + ": cannot read the mesh (not a valid obj file)");
  }
  return from_soup(soup.first, soup.second, name);
}

/// An assimp scene's triangles as one welded mesh; refuses indices past a mesh's vertices.
TriMesh from_assimp(const aiScene* scene, const Assimp::Importer& importer,
                    const std::string& name) {
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw std::runtime_error(name + ": cannot read the mesh (assimp: " + importer.GetErrorString() +
                             ")");
  TriMesh m;
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* am = scene->mMeshes[k];
    if (!am || (am->mNumVertices > 0 && !am->mVertices)) continue;
    const int base = static_cast<int>(v.size());
    for (unsigned i = 0; i < am->mNumVertices; ++i)
      v.push_back({am->mVertices[i].x, am->mVertices[i].y, am->mVertices[i].z});
    for (unsigned t = 0; am->mFaces && t < am->mNumFaces; ++t) {
      const aiFace& face = am->mFaces[t];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      for (unsigned c = 0; c < 3; ++c)
        if (face.mIndices[c] >= am->mNumVertices)
          throw std::runtime_error(name + ": face " + std::to_string(t) +
                                   " refers to a missing vertex");
      f.push_back({base + int(face.mIndices[0]), base + int(face.mIndices[1]),
                   base + int(face.mIndices[2])});
    }
  }
  m.V.resize(v.size(), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.V.row(i) << v[i][0], v[i][1], v[i][2];
  check_finite(m, name);
  m.F.resize(f.size(), 3);
  for (std::size_t t = 0; t < f.size(); ++t) m.F.row(t) << f[t][0], f[t][1], f[t][2];
  if (m.F.rows() == 0) return m;
  return weld_vertices(m);
}

constexpr unsigned kAssimpSteps = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices;

}  // namespace

TriMesh read_mesh_assimp(const std::filesystem::path& file) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file.string(), kAssimpSteps);
  return from_assimp(scene, importer, file.string());
}

TriMesh read_mesh(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw std::runtime_error(file.string() + ": no such mesh file");
  const std::string ext = lower_ext(file);
  if (!is_cgal_format(ext)) return read_mesh_assimp(file);
  std::ifstream in(file, ext == "ply" ? std::ios::in | std::ios::binary : std::ios::in);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the mesh file");
  return read_soup(in, ext, file.string());
}

TriMesh read_mesh_from_memory(std::string_view bytes, const std::string& format,
                              const std::string& name) {
  std::string ext = format;
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  if (is_cgal_format(ext)) {
    std::istringstream in(std::string(bytes), std::ios::in | std::ios::binary);
    return read_soup(in, ext, name);
  }
  if (bytes.empty()) throw std::runtime_error(name + ": empty file, not a mesh");
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFileFromMemory(bytes.data(), bytes.size(), kAssimpSteps, ext.c_str());
  return from_assimp(scene, importer, name);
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
