// Output files are written whole or not at all: into a temporary file beside
// the target, renamed over it only once complete.
#pragma once

#include <fstream>
#include <string>

namespace coba::apps {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  [[nodiscard]] bool is_open() const { return out_.is_open(); }
  std::ofstream& stream() { return out_; }
  /// Flushes, closes and renames onto the target. False (with `error`) on failure.
  bool commit(std::string& error);
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `text` to `path` through an AtomicFile. False (with `error`
/// naming the file) when it cannot be opened, written or renamed.
bool write_file_atomically(const std::string& path, const std::string& text, std::string& error);

}  // namespace coba::apps
