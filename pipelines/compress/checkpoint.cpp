#include "pipelines/compress/checkpoint.hpp"

#include <stdexcept>

#include "pipelines/common/binary_file.hpp"

namespace pipelines {
namespace {

const BinaryFileKind& checkpoint_kind() {
  // 2: tracked paths, animation frames, wall velocities; 3: the identity's sample hash;
  // 4: the levelling of the top (BedState, RunCursor)
  static const BinaryFileKind kind{
      {'G', 'A', 'N', 'G', 'U', 'E', 'C', 'K'},
      4,
      {sizeof(dem::Vec3), sizeof(dem::Quat), sizeof(BedState), sizeof(CurvePoint),
       sizeof(dem::ContactRecord), sizeof(RunCursor), sizeof(long), sizeof(std::size_t),
       sizeof(TrajectorySample)},
      "checkpoint",
      "gangue compress checkpoint"};
  return kind;
}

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
  io.put_or_get(ck.identity.sample_hash);
  io.put_or_get(ck.cursor);
  raw_state_fields(io, ck.dem);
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

struct Out : BinaryOut {
  void count_snapshots(const std::vector<StateSnapshot>& v) {
    w.put(static_cast<std::uint64_t>(v.size()));
  }
};

struct In : BinaryIn {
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
  write_framed_file(file, checkpoint_kind(), out.w.bytes());
}

CompressCheckpoint read_checkpoint(const std::filesystem::path& file) {
  const std::string payload = read_framed_file(file, checkpoint_kind());
  In io{{BinaryReader(payload, file, "checkpoint")}};
  CompressCheckpoint ck;
  fields(io, ck);
  if (io.r.offset() != payload.size())
    throw std::runtime_error(file.string() + ": checkpoint has trailing bytes (corrupt)");
  return ck;
}

}  // namespace pipelines
