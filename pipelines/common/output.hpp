#pragma once
/// \file Safe output: atomic files (temporary + rename) and results folders that are never
/// silently overwritten.

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace pipelines {

/// A file written to "<dir>/.<name>.tmp<pid>", flushed to disk (fsync) and renamed into place
/// by commit(), so after a kill or a power cut the final name holds the old or the complete
/// new content. Destroyed without commit() (an exception, an early return) it removes the
/// temporary, so a reader never finds a truncated file under the final name.
class AtomicFile {
 public:
  /// \throws std::runtime_error naming the path when it cannot be created.
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();
  std::ostream& stream() { return out_; }
  const std::filesystem::path& path() const { return path_; }
  /// Flushes, checks the stream and renames. \throws std::runtime_error on a write error.
  void commit();

 private:
  std::filesystem::path path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `content` to `path` atomically.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Creates the results folder `dir`. If it exists and is not empty: with force, it is kept
/// and its files are replaced one by one as new ones are committed; without, this throws a
/// std::runtime_error that names the folder and suggests --force.
void prepare_output_dir(const std::filesystem::path& dir, bool force);

}  // namespace pipelines
