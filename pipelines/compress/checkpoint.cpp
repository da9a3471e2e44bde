#include "pipelines/compress/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "pipelines/common/hash.hpp"
#include "pipelines/common/output.hpp"

namespace pipelines {
namespace {

// Layout: magic, version, record sizes (a different build refuses the file), the payload,
// then the FNV-1a hash of the payload (a truncated or damaged file is refused).
constexpr char kMagic[8] = {'G', 'A', 'N', 'G', 'U', 'E', 'C', 'K'};
constexpr std::uint32_t kVersion = 2;  // 2: tracked paths, animation frames, wall velocities

std::vector<std::uint32_t> record_sizes() {
  return {sizeof(dem::Vec3),  sizeof(dem::Quat),          sizeof(BedState),
          sizeof(CurvePoint), sizeof(dem::ContactRecord), sizeof(RunCursor),
          sizeof(long),       sizeof(std::size_t),        sizeof(TrajectorySample)};
}

class Writer {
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

class Reader {
 public:
  Reader(std::string_view bytes, const std::filesystem::path& file) : b_(bytes), file_(file) {}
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
    throw std::runtime_error(file_.string() + ": checkpoint is truncated or corrupt (at byte " +
                             std::to_string(at_) + " of " + std::to_string(b_.size()) + ")");
  }
  std::string_view b_;
  const std::filesystem::path& file_;
  std::size_t at_ = 0;
};

template <class IO, class V>
void snapshots(IO& io, V& v) {
  io.count_snapshots(v);
  for (auto& s : v) {
    io.put_or_get(s.label);
    io.put_or_get(s.step);
    io.put_or_get(s.time);
    io.put_or_get(s.strain);
    io.put_or_get(s.stress);
    io.put_or_get(s.platen_z);
    io.put_or_get(s.body_pos);
    io.put_or_get(s.body_vel);
    io.put_or_get(s.body_omega);
    io.put_or_get(s.body_quat);
    io.put_or_get(s.body_contact_force);
    io.put_or_get(s.sphere_pos);
    io.put_or_get(s.contacts);
  }
}

template <class IO, class Ck>
void fields(IO& io, Ck& ck) {
  io.put_or_get(ck.identity.config_file);
  io.put_or_get(ck.identity.overrides);
  io.put_or_get(ck.identity.config_hash);
  io.put_or_get(ck.identity.seed);
  io.put_or_get(ck.cursor);
  auto& d = ck.dem;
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
  // from the wall's built velocity (version 2).
  io.put_or_get(d.wall_velocities);
  io.put_or_get(d.pair_i);
  io.put_or_get(d.pair_j);
  io.put_or_get(d.pair_spring);
  io.put_or_get(d.wall_sphere);
  io.put_or_get(d.wall_index);
  io.put_or_get(d.wall_spring);
  io.put_or_get(ck.bed);
  io.put_or_get(ck.initial_height);
  io.put_or_get(ck.curve);
  io.put_or_get(ck.warnings);
  io.put_or_get(ck.tracked);
  io.put_or_get(ck.trajectory);
  io.put_or_get(ck.tracked_max_speed);
  snapshots(io, ck.snapshots);
  snapshots(io, ck.animation);
}

struct Out {
  Writer w;
  template <class T>
  void put_or_get(const T& v) {
    w.put(v);
  }
  void count_snapshots(const std::vector<StateSnapshot>& v) {
    w.put(static_cast<std::uint64_t>(v.size()));
  }
};

struct In {
  Reader r;
  template <class T>
  void put_or_get(T& v) {
    r.get(v);
  }
  void count_snapshots(std::vector<StateSnapshot>& v) {
    std::uint64_t n = 0;
    r.get(n);
    if (n > 1'000'000) throw std::runtime_error("checkpoint: implausible number of stored states");
    v.resize(static_cast<std::size_t>(n));
  }
};

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const CompressCheckpoint& ck) {
  Out out;
  fields(out, ck);
  Hash h;
  h.add(out.w.bytes());
  Writer head;
  head.put(kMagic);
  head.put(kVersion);
  head.put(record_sizes());
  AtomicFile f(file);
  f.stream() << head.bytes() << out.w.bytes();
  f.stream().write(reinterpret_cast<const char*>(&h.h), sizeof h.h);
  f.commit();
}

CompressCheckpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the checkpoint");
  std::ostringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  Reader head(bytes, file);
  char magic[8] = {};
  std::uint32_t version = 0;
  if (bytes.size() < sizeof magic + sizeof version + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof magic) != 0)
    throw std::runtime_error(file.string() + ": not a gangue compress checkpoint");
  head.get(magic);
  head.get(version);
  if (version != kVersion)
    throw std::runtime_error(file.string() + ": checkpoint format version " +
                             std::to_string(version) + ", this gangue reads version " +
                             std::to_string(kVersion));
  std::vector<std::uint32_t> sizes;
  head.get(sizes);
  if (sizes != record_sizes())
    throw std::runtime_error(file.string() +
                             ": checkpoint written by a different build of gangue (record "
                             "sizes differ); resume with the executable that wrote it");
  const std::size_t start = head.offset();
  if (bytes.size() < start + sizeof(std::uint64_t))
    throw std::runtime_error(file.string() + ": checkpoint is truncated (no checksum)");
  const std::string_view payload(bytes.data() + start,
                                 bytes.size() - start - sizeof(std::uint64_t));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  Hash h;
  h.add(payload);
  if (h.h != stored)
    throw std::runtime_error(file.string() +
                             ": checkpoint is corrupt or truncated (checksum mismatch)");
  In io{Reader(payload, file)};
  CompressCheckpoint ck;
  fields(io, ck);
  if (io.r.offset() != payload.size())
    throw std::runtime_error(file.string() + ": checkpoint has trailing bytes (corrupt)");
  return ck;
}

}  // namespace pipelines
