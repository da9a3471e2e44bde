#include "clump/mesh_io.hpp"

#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace clump {
namespace {

void check_finite(const TriMesh& m, const std::string& name) {
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (!m.V.row(i).allFinite())
      throw std::runtime_error(name + ": vertex " + std::to_string(i) +
                               " has a non-finite coordinate (nan or inf)");
}

[[noreturn]] void bad(const std::string& name, const std::string& what) {
  throw std::runtime_error(name + ": cannot read the mesh: " + what);
}

// --- Pre-checks -----------------------------------------------------------------------------
// assimp 5.2.5 (Debian 12) trusts the counts a PLY or OFF header declares: it reserves them
// before reading any data, and its ASCII PLY loop runs on to the declared count past the end of
// the file. Measured with this assimp: a 300-byte binary PLY claiming 3e8 vertices took 11.7 GB
// and 63 s before "File corrupted"; an ASCII PLY claiming 3e7 vertices ran 145 s and was then
// accepted with 3e7 zero vertices; a truncated OFF was accepted with 12 empty faces, and the OFF
// face "3 0 1 9" of a 4-vertex file as a triangle. So the structure (header, counts, list
// lengths, OFF indices) is walked here before assimp sees the bytes; nothing is stored, and what
// the file cannot hold is refused naming the header line or the item. assimp's post-processing
// steps (Triangulate, JoinIdenticalVertices) crash on a face index past the vertices (segfaults
// on a truncated binary PLY and on one corrupt index; an abort on a truncated OFF), so none is
// run: from_assimp checks the faces and splits them itself.

/// Splits off the next line of `s` from `pos`. `eol` is the line end ("\n", "\r\n" or a lone
/// "\r", as Rhino 7 writes PLY headers); empty: any of them. \returns false at the end of `s`.
bool next_line(std::string_view s, std::size_t& pos, std::string_view& line,
               std::string_view eol = {}) {
  if (pos >= s.size()) return false;
  const std::size_t end = eol.empty() ? s.find_first_of("\r\n", pos) : s.find(eol, pos);
  if (end == std::string_view::npos) {
    line = s.substr(pos);
    pos = s.size();
    return true;
  }
  line = s.substr(pos, end - pos);
  pos = end + (eol.empty() ? 1 : eol.size());
  if (eol.empty() && s[end] == '\r' && pos < s.size() && s[pos] == '\n') ++pos;
  return true;
}

/// The line end of the first line of `s`: "\r\n", "\r" or "\n" (binary data follows a PLY
/// header straight after its end_header line, so the header's own line end must be known).
std::string_view first_eol(std::string_view s) {
  const std::size_t end = s.find_first_of("\r\n");
  if (end == std::string_view::npos || s[end] == '\n') return "\n";
  return end + 1 < s.size() && s[end + 1] == '\n' ? "\r\n" : "\r";
}

std::vector<std::string> words(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > b) out.emplace_back(line.substr(b, i - b));
  }
  return out;
}

/// A count token: a non-negative integer of at most 15 digits, else false.
bool parse_count(std::string_view tok, unsigned long long& n) {
  if (tok.empty() || tok.size() > 15 ||
      !std::all_of(tok.begin(), tok.end(), [](unsigned char c) { return std::isdigit(c); }))
    return false;
  n = std::stoull(std::string(tok));
  return true;
}

/// An ASCII PLY value: a decimal number as strtod reads it, nan and inf included (check_finite
/// refuses those later, by vertex). assimp 5.2.5 leaks the mesh it was building when a value is
/// not a number (assimp/assimp#5717, fixed in 5.4.3), so such a file is refused here.
bool is_number(std::string_view tok) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return !tok.empty() && ec == std::errc() && end == tok.data() + tok.size();
}
/// `tok` for a message: at most 20 characters, bytes outside printable ASCII as \xHH.
std::string printable(std::string_view tok) {
  std::string out;
  for (std::size_t i = 0; i < tok.size() && i < 20; ++i) {
    const auto c = static_cast<unsigned char>(tok[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (tok.size() > 20) out += "...";
  return out;
}
/// Bytes of a PLY scalar type, 0 when the name is not one.
int ply_type_size(const std::string& t) {
  static const std::map<std::string, int> kSizes = {
      {"char", 1},   {"int8", 1},    {"uchar", 1},  {"uint8", 1},  {"short", 2}, {"int16", 2},
      {"ushort", 2}, {"uint16", 2},  {"int", 4},    {"int32", 4},  {"uint", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kSizes.find(t);
  return it == kSizes.end() ? 0 : it->second;
}

struct PlyProperty {
  int size = 0;        ///< bytes of the value (of each item of a list)
  int count_size = 0;  ///< > 0: a list whose length has this many bytes
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

/// Walks a PLY's header and data without storing them: every declared item must be there, and
/// each list length read from the data must fit in what is left.
/// \returns the bytes to give assimp instead of the file's when assimp would misread them (else
///          empty): assimp 5.2.5 skips a '\n' after the end_header line, so a binary PLY whose
///          first data byte is 0x0A (one in 256 of them: the low byte of the first x) loses it
///          unless the header's lines end in CRLF, which it parses correctly; the header is
///          rewritten so.
std::string precheck_ply(std::string_view s, const std::string& name) {
  std::size_t pos = 0;
  std::string_view line;
  const std::string_view eol = first_eol(s);
  if (!next_line(s, pos, line, eol) || words(line) != std::vector<std::string>{"ply"})
    bad(name, "not a PLY file (it does not start with 'ply')");
  enum class Format { kNone, kAscii, kLittle, kBig } format = Format::kNone;
  std::vector<PlyElement> elements;
  bool ended = false;
  for (long n = 2; next_line(s, pos, line, eol); ++n) {
    const std::vector<std::string> w = words(line);
    const std::string where = "header line " + std::to_string(n);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
      break;
    }
    if (w[0] == "format") {
      if (w.size() < 2) bad(name, where + ": 'format' without a format");
      if (w[1] == "ascii")
        format = Format::kAscii;
      else if (w[1] == "binary_little_endian")
        format = Format::kLittle;
      else if (w[1] == "binary_big_endian")
        format = Format::kBig;
      else
        bad(name, where + ": unknown format '" + w[1] + "'");
    } else if (w[0] == "element") {
      PlyElement e;
      if (w.size() != 3 || !parse_count(w[2], e.count))
        bad(name, where + ": expected 'element NAME COUNT', got '" + std::string(line) + "'");
      e.name = w[1];
      elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (elements.empty()) bad(name, where + ": a property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.count_size = ply_type_size(w[2]);
        p.size = ply_type_size(w[3]);
        const bool float_count = w[2].find("float") != std::string::npos || w[2] == "double";
        if (p.count_size == 0 || p.size == 0 || float_count)
          bad(name, where + ": expected 'property list COUNT_TYPE TYPE NAME', got '" +
                        std::string(line) + "'");
      } else if (w.size() == 3 && ply_type_size(w[1]) > 0) {
        p.size = ply_type_size(w[1]);
      } else {
        bad(name, where + ": expected 'property TYPE NAME', got '" + std::string(line) + "'");
      }
      elements.back().properties.push_back(p);
    } else {
      bad(name, where + ": unknown header keyword '" + w[0] + "'");
    }
  }
  if (!ended) bad(name, "the PLY header has no end_header");
  if (format == Format::kNone) bad(name, "the PLY header has no format line");
  std::string rewritten;
  if (format != Format::kAscii && eol != "\r\n" && pos < s.size() && s[pos] == '\n') {
    std::size_t at = 0;
    for (std::string_view l; at < pos && next_line(s, at, l, eol);)
      rewritten.append(l).append("\r\n");
    rewritten.append(s.substr(pos));
  }

  if (format == Format::kAscii) {
    std::size_t i = pos;
    auto token = [&](std::string_view& t) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      const std::size_t b = i;
      while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      t = s.substr(b, i - b);
      return i > b;
    };
    for (const PlyElement& e : elements) {
      std::size_t tokens = 0;  // each needs at least 2 bytes ("0 "): bound the count first
      for (const PlyProperty& p : e.properties) tokens += 1 + (p.count_size > 0 ? 1 : 0);
      if (tokens > 0 && e.count > (s.size() - i) / (2 * tokens - 1) + 1)
        bad(name, "the header declares " + std::to_string(e.count) + " " + e.name +
                      " items, more than the " + std::to_string(s.size() - i) +
                      " bytes left can hold (truncated file?)");
      for (unsigned long long item = 0; item < e.count; ++item)
        for (const PlyProperty& p : e.properties) {
          const auto where = [&] {
            return e.name + " " + std::to_string(item) + " of " + std::to_string(e.count);
          };
          std::string_view t;
          unsigned long long len = 1;
          if (p.count_size > 0 && !(token(t) && parse_count(t, len)))
            bad(name, where() + ": bad or missing list length (truncated file?)");
          for (unsigned long long k = 0; k < len; ++k) {
            if (!token(t)) bad(name, where() + ": the file ends early (truncated file?)");
            if (!is_number(t))
              bad(name, where() + ": '" + printable(t) + "' is not a number (corrupt file?)");
          }
        }
    }
    return rewritten;
  }
  const std::size_t size = s.size();
  std::size_t at = pos;
  for (const PlyElement& e : elements) {
    std::size_t fixed = 0;  // the least bytes one item takes (an empty list: its length only)
    bool lists = false;
    for (const PlyProperty& p : e.properties) {
      fixed += static_cast<std::size_t>(p.count_size > 0 ? p.count_size : p.size);
      lists = lists || p.count_size > 0;
    }
    if (fixed > 0 && e.count > (size - at) / fixed)
      bad(name, "the header declares " + std::to_string(e.count) + " " + e.name +
                    " items of at least " + std::to_string(fixed) + " bytes, but only " +
                    std::to_string(size - at) + " bytes are left (truncated file?)");
    if (!lists) {
      at += static_cast<std::size_t>(e.count) * fixed;
      continue;
    }
    for (unsigned long long item = 0; item < e.count; ++item)
      for (const PlyProperty& p : e.properties) {
        const std::string where = e.name + " " + std::to_string(item);
        if (p.count_size == 0) {
          at += static_cast<std::size_t>(p.size);
          if (at > size) bad(name, where + ": the file ends early (truncated file?)");
          continue;
        }
        if (at + static_cast<std::size_t>(p.count_size) > size)
          bad(name, where + ": the file ends early (truncated file?)");
        std::uint64_t len = 0;
        for (int k = 0; k < p.count_size; ++k) {
          const int byte = format == Format::kBig ? k : p.count_size - 1 - k;
          len = (len << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(byte)]);
        }
        at += static_cast<std::size_t>(p.count_size);
        if (len * static_cast<std::uint64_t>(p.size) > size - at)
          bad(name, where + ": a list of " + std::to_string(len) + " items does not fit in the " +
                        std::to_string(size - at) + " bytes left (truncated file?)");
        at += static_cast<std::size_t>(len) * static_cast<std::size_t>(p.size);
      }
  }
  return rewritten;
}

/// OFF: the counts line, then one line per vertex and per face, each face's indices naming a
/// vertex (assimp 5.2.5 takes "3 0 1 9" of a 4-vertex file as a triangle without a word).
void precheck_off(std::string_view s, const std::string& name) {
  std::size_t pos = 0;
  std::string_view line;
  long line_no = 0;
  // The next line holding anything once its comment is cut; false at the end.
  auto next = [&](std::vector<std::string>& w) {
    while (next_line(s, pos, line)) {
      ++line_no;
      if (const auto hash = line.find('#'); hash != std::string_view::npos)
        line = line.substr(0, hash);
      w = words(line);
      if (!w.empty()) return true;
    }
    return false;
  };
  std::vector<std::string> w;
  if (!next(w)) bad(name, "empty file");
  const std::string key = w[0];
  if (key.size() < 3 || key.compare(key.size() - 3, 3, "OFF") != 0)
    bad(name, "not an OFF file (it does not start with OFF)");
  if (key.find('n') != std::string::npos || key.find('4') != std::string::npos)
    bad(name, "'" + key + "' (n-dimensional or homogeneous OFF) is not read; convert to OFF");
  if (w.size() > 1 && w[1] == "BINARY")
    bad(name, "binary OFF is not read; convert the mesh to PLY or STL");
  if (w.size() == 1 && !next(w)) bad(name, "no vertex and face counts");
  const std::size_t at = w[0] == key ? 1 : 0;
  unsigned long long nv = 0, nf = 0;
  if (w.size() < at + 2 || !parse_count(w[at], nv) || !parse_count(w[at + 1], nf))
    bad(name, "line " + std::to_string(line_no) + ": expected 'VERTICES FACES EDGES' counts");
  // Each vertex line takes at least 6 bytes ("0 0 0\n"), each face line 8: bound them first.
  if (nv > s.size() / 6 || nf > s.size() / 8)
    bad(name, "the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                  " faces, more than the file's " + std::to_string(s.size()) +
                  " bytes can hold (truncated file?)");
  for (unsigned long long i = 0; i < nv; ++i) {
    if (!next(w))
      bad(name, "the file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
                    " vertices (truncated file?)");
    if (w.size() < 3) bad(name, "line " + std::to_string(line_no) + ": expected a vertex 'x y z'");
  }
  for (unsigned long long f = 0; f < nf; ++f) {
    if (!next(w))
      bad(name, "the file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                    " faces (truncated file?)");
    unsigned long long k = 0;
    if (!parse_count(w[0], k) || k + 1 > w.size())
      bad(name, "line " + std::to_string(line_no) + ": expected a face 'N i1 ... iN'");
    for (std::size_t c = 1; c <= k; ++c) {
      unsigned long long v = 0;
      if (!parse_count(w[c], v) || v >= nv)
        bad(name, "line " + std::to_string(line_no) + ": vertex index " + w[c] +
                      " is not one of the " + std::to_string(nv) + " vertices");
    }
  }
}

/// The pre-checks for the format; \returns bytes to read instead, or empty (see precheck_ply).
std::string precheck(std::string_view bytes, const std::string& ext, const std::string& name) {
  if (bytes.empty()) throw std::runtime_error(name + ": empty file, not a mesh");
  if (ext == "ply") return precheck_ply(bytes, name);
  if (ext == "off") precheck_off(bytes, name);
  return {};
}

/// Appends the triangles of one assimp mesh, its vertices mapped by `to_world`: polygons split
/// into fans, points and lines dropped, an index past the mesh's vertices refused.
void append_mesh(const aiMesh& am, const aiMatrix4x4& to_world, const std::string& name,
                 std::vector<std::array<double, 3>>& v, std::vector<std::array<int, 3>>& f) {
  if (am.mNumVertices > 0 && !am.mVertices) return;
  const int base = static_cast<int>(v.size());
  const aiMatrix4x4& t = to_world;
  for (unsigned i = 0; i < am.mNumVertices; ++i) {
    const double x = am.mVertices[i].x, y = am.mVertices[i].y, z = am.mVertices[i].z;
    v.push_back({t.a1 * x + t.a2 * y + t.a3 * z + t.a4, t.b1 * x + t.b2 * y + t.b3 * z + t.b4,
                 t.c1 * x + t.c2 * y + t.c3 * z + t.c4});
  }
  for (unsigned k = 0; am.mFaces && k < am.mNumFaces; ++k) {
    const aiFace& face = am.mFaces[k];
    if (face.mNumIndices < 3 || !face.mIndices) continue;  // points and lines: no surface
    for (unsigned c = 0; c < face.mNumIndices; ++c)
      if (face.mIndices[c] >= am.mNumVertices)
        throw std::runtime_error(name + ": face " + std::to_string(k) + " refers to vertex " +
                                 std::to_string(face.mIndices[c]) + " of " +
                                 std::to_string(am.mNumVertices) + " (corrupt file?)");
    for (unsigned c = 1; c + 1 < face.mNumIndices; ++c)
      f.push_back({base + int(face.mIndices[0]), base + int(face.mIndices[c]),
                   base + int(face.mIndices[c + 1])});
  }
}

/// Every mesh a node (or its children) places, in the scene's frame. Depth-limited: a corrupt
/// file cannot recurse without end.
void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, int depth,
                 const std::string& name, std::vector<std::array<double, 3>>& v,
                 std::vector<std::array<int, 3>>& f, bool& placed) {
  if (depth > 64) throw std::runtime_error(name + ": the scene's node tree is deeper than 64");
  const aiMatrix4x4 to_world = parent * node.mTransformation;
  for (unsigned k = 0; node.mMeshes && k < node.mNumMeshes; ++k) {
    if (node.mMeshes[k] >= scene.mNumMeshes || !scene.mMeshes[node.mMeshes[k]]) continue;
    append_mesh(*scene.mMeshes[node.mMeshes[k]], to_world, name, v, f);
    placed = true;
  }
  for (unsigned c = 0; node.mChildren && c < node.mNumChildren; ++c)
    if (node.mChildren[c])
      append_node(scene, *node.mChildren[c], to_world, depth + 1, name, v, f, placed);
}

/// An assimp scene's surfaces as one welded triangle mesh in the scene's frame (node transforms
/// applied, as glTF and 3MF place their meshes).
TriMesh from_assimp(const aiScene* scene, const Assimp::Importer& importer,
                    const std::string& name) {
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw std::runtime_error(name + ": cannot read the mesh (assimp: " + importer.GetErrorString() +
                             ")");
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;
  bool placed = false;
  append_node(*scene, *scene->mRootNode, aiMatrix4x4(), 0, name, v, f, placed);
  if (!placed)  // no node places a mesh: take them as they are
    for (unsigned k = 0; k < scene->mNumMeshes; ++k)
      if (scene->mMeshes[k]) append_mesh(*scene->mMeshes[k], aiMatrix4x4(), name, v, f);
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    m.V.row(static_cast<Eigen::Index>(i)) << v[i][0], v[i][1], v[i][2];
  check_finite(m, name);
  if (f.empty())
    throw std::runtime_error(name + ": empty mesh (no triangles): " + std::to_string(v.size()) +
                             " vertices and no faces");
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t t = 0; t < f.size(); ++t)
    m.F.row(static_cast<Eigen::Index>(t)) << f[t][0], f[t][1], f[t][2];
  return weld_vertices(m);
}

std::string normalised_ext(std::string e) {
  if (!e.empty() && e[0] == '.') e.erase(0, 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace

TriMesh read_mesh(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw std::runtime_error(file.string() + ": no such mesh file");
  const std::string ext = normalised_ext(file.extension().string());
  const auto size = std::filesystem::file_size(file, ec);
  if (ec || size == 0) throw std::runtime_error(file.string() + ": empty file, not a mesh");
  if (ext == "ply" || ext == "off") {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error(file.string() + ": cannot open the mesh file");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string rewritten = precheck(bytes, ext, file.string());
    if (!rewritten.empty()) return read_mesh_from_memory(rewritten, ext, file.string());
  }
  // From the file, not from memory: an OBJ or a glTF may refer to files beside it.
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file.string(), 0);
  return from_assimp(scene, importer, file.string());
}

TriMesh read_mesh_from_memory(std::string_view bytes, const std::string& format,
                              const std::string& name) {
  const std::string ext = normalised_ext(format);
  const std::string rewritten = precheck(bytes, ext, name);
  if (!rewritten.empty()) bytes = rewritten;
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, ext.c_str());
  return from_assimp(scene, importer, name);
}

TriMesh load_mesh(const std::filesystem::path& file, const RepairOptions& options) {
  return validate_mesh(read_mesh(file), file.string(), options);
}

std::string encode_mesh(const TriMesh& mesh, const std::string& format) {
  std::string id = format == "stl"   ? "stlb"
                   : format == "ply" ? "plyb"
                   : format == "glb" ? "glb2"
                                     : format;
  if (id != "stlb" && id != "stl" && id != "obj" && id != "plyb" && id != "stla" && id != "glb2")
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
