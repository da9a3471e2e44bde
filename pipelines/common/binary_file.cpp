#include "pipelines/common/binary_file.hpp"

#include <fstream>
#include <sstream>

#include "pipelines/common/hash.hpp"
#include "pipelines/common/output.hpp"

namespace pipelines {

// Layout: magic, version, record sizes, the payload, then the FNV-1a hash of the payload.
void write_framed_file(const std::filesystem::path& file, const BinaryFileKind& kind,
                       const std::string& payload) {
  Hash h;
  h.add(payload);
  BinaryWriter head;
  head.put(kind.magic);
  head.put(kind.version);
  head.put(kind.sizes);
  AtomicFile f(file);
  f.stream() << head.bytes() << payload;
  f.stream().write(reinterpret_cast<const char*>(&h.h), sizeof h.h);
  f.commit();
}

std::string read_framed_file(const std::filesystem::path& file, const BinaryFileKind& kind) {
  const std::string name = file.string() + ": ";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(name + "cannot read the " + kind.noun);
  std::ostringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  BinaryReader head(bytes, file, kind.noun);
  char magic[8] = {};
  std::uint32_t version = 0;
  if (bytes.size() < sizeof magic + sizeof version + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kind.magic, sizeof magic) != 0)
    throw std::runtime_error(name + "not a " + kind.title);
  head.get(magic);
  head.get(version);
  if (version != kind.version)
    throw std::runtime_error(name + kind.noun + " format version " + std::to_string(version) +
                             ", this gangue reads version " + std::to_string(kind.version));
  std::vector<std::uint32_t> sizes;
  head.get(sizes);
  if (sizes != kind.sizes)
    throw std::runtime_error(name + kind.noun +
                             " written by a different build of gangue (record sizes differ); "
                             "read it with the executable that wrote it");
  const std::size_t start = head.offset();
  if (bytes.size() < start + sizeof(std::uint64_t))
    throw std::runtime_error(name + kind.noun + " is truncated (no checksum)");
  std::string payload = bytes.substr(start, bytes.size() - start - sizeof(std::uint64_t));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  Hash h;
  h.add(payload);
  if (h.h != stored)
    throw std::runtime_error(name + kind.noun + " is corrupt or truncated (checksum mismatch)");
  return payload;
}

}  // namespace pipelines
