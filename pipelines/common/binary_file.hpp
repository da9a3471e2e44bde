#pragma once
/// \file Binary state files of gangue (compress checkpoints, dem state files): a payload of
/// trivially copyable records written in the machine's layout, framed by a magic, a format
/// version and the sizes of the stored records (a different build refuses the file), and
/// followed by the FNV-1a hash of the payload (a truncated or damaged file is refused).
/// Written atomically (temporary + rename): a kill at any moment leaves the previous file.
/// Meant for the same executable on the same machine, not as an exchange format.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "dem/system.hpp"

namespace pipelines {

/// What a framed file is, for its header and for the messages that refuse it.
struct BinaryFileKind {
  char magic[8];                     ///< first 8 bytes of the file
  std::uint32_t version;             ///< format version this build writes and reads
  std::vector<std::uint32_t> sizes;  ///< sizes of the records the payload stores [bytes]
  std::string noun;                  ///< "checkpoint", "state file": in every message
  std::string title;                 ///< "gangue compress checkpoint": what a foreign file is not
};

/// Appends records to a payload.
class BinaryWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buf_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(v.size()));
    buf_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    buf_.append(s);
  }
  void put(const std::vector<std::string>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const std::string& s : v) put(s);
  }
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

/// Reads records back from a payload; a count or record past its end is refused as
/// truncated or corrupt, naming the file and the byte.
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, const std::filesystem::path& file, std::string noun)
      : b_(bytes), file_(file), noun_(std::move(noun)) {}
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof v);
    std::memcpy(&v, b_.data() + at_, sizeof v);
    at_ += sizeof v;
  }
  template <class T>
  void get(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t n = count(sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), b_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  void get(std::string& s) {
    const std::size_t n = count(1);
    s.assign(b_.data() + at_, n);
    at_ += n;
  }
  void get(std::vector<std::string>& v) {
    const std::size_t n = count(sizeof(std::uint64_t));
    v.resize(n);
    for (std::string& s : v) get(s);
  }
  std::size_t offset() const { return at_; }
  std::size_t size() const { return b_.size(); }

 private:
  std::size_t count(std::size_t element) {
    std::uint64_t n = 0;
    get(n);
    if (n > (b_.size() - at_) / element) corrupt();
    return static_cast<std::size_t>(n);
  }
  void need(std::size_t n) {
    if (n > b_.size() - at_) corrupt();
  }
  [[noreturn]] void corrupt() const {
    throw std::runtime_error(file_.string() + ": " + noun_ + " is truncated or corrupt (at byte " +
                             std::to_string(at_) + " of " + std::to_string(b_.size()) + ")");
  }
  std::string_view b_;
  const std::filesystem::path& file_;
  std::string noun_;
  std::size_t at_ = 0;
};

/// Writing and reading share one list of fields: `fields(io, x)` calls io.put_or_get on each.
struct BinaryOut {
  BinaryWriter w;
  template <class T>
  void put_or_get(const T& v) {
    w.put(v);
  }
};
struct BinaryIn {
  BinaryReader r;
  template <class T>
  void put_or_get(T& v) {
    r.get(v);
  }
};

/// The evolving state of a dem::System (dem::System::raw_state()), in a fixed order.
template <class IO, class State>
void raw_state_fields(IO& io, State& d) {
  io.put_or_get(d.time);
  io.put_or_get(d.step);
  io.put_or_get(d.pos);
  io.put_or_get(d.vel);
  io.put_or_get(d.omega);
  io.put_or_get(d.angmom);
  io.put_or_get(d.force);
  io.put_or_get(d.torque);
  io.put_or_get(d.quat);
  io.put_or_get(d.wall_points);
  // A servo platen sets its own speed each step: without it a resumed servo run would start
  // from the wall's built velocity.
  io.put_or_get(d.wall_velocities);
  io.put_or_get(d.pair_i);
  io.put_or_get(d.pair_j);
  io.put_or_get(d.pair_spring);
  io.put_or_get(d.wall_sphere);
  io.put_or_get(d.wall_index);
  io.put_or_get(d.wall_spring);
}

/// Writes header, payload and checksum atomically. \throws std::runtime_error naming the file.
void write_framed_file(const std::filesystem::path& file, const BinaryFileKind& kind,
                       const std::string& payload);

/// The payload of a framed file, checked. \throws std::runtime_error naming the file and
/// what is wrong: missing or unreadable, not this kind of file, another format version,
/// written by a different build (record sizes), truncated or corrupt (checksum).
std::string read_framed_file(const std::filesystem::path& file, const BinaryFileKind& kind);

}  // namespace pipelines
