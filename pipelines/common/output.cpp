#include "pipelines/common/output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <stdexcept>
#include <system_error>

namespace pipelines {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  // Built by appends: the one-expression concatenation trips GCC 12's -Wrestrict (PR 105329).
  std::string name = ".";
  name += path_.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  tmp_ = path_.parent_path() / name;
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(path_.string() + ": cannot create the file for writing");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

namespace {
/// Flushes a file's (or a folder's) data to the disk, so that after a power cut the renamed
/// file is either the old one or the complete new one, never an empty or short one.
void sync_path(const std::filesystem::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}
}  // namespace

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_.string() + ": write failed (disk full?)");
  out_.close();
  if (out_.fail())
    throw std::runtime_error(path_.string() + ": write failed on close (disk full?)");
  sync_path(tmp_);
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec)
    throw std::runtime_error(path_.string() +
                             ": cannot move the finished file into place: " + ec.message());
  sync_path(path_.parent_path().empty() ? std::filesystem::path(".") : path_.parent_path());
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFile f(path);
  f.stream() << content;
  f.commit();
}

void prepare_output_dir(const std::filesystem::path& dir, bool force) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec)) {
    if (!std::filesystem::is_directory(dir, ec))
      throw std::runtime_error(dir.string() + ": exists and is not a folder");
    if (!std::filesystem::is_empty(dir, ec) && !force)
      throw std::runtime_error(dir.string() +
                               ": results folder exists and is not empty; choose another --out "
                               "or pass --force to replace its files");
    return;
  }
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error(dir.string() + ": cannot create the results folder: " + ec.message());
}

}  // namespace pipelines
