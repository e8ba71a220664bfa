// Output files are written whole or not at all: into a temporary file beside
// the target, renamed over it only once complete. `-` is standard output; an
// existing target that is not a regular file (/dev/null, a pipe) is written
// directly, since renaming over a device would replace it.
#pragma once

#include <fstream>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace coba::apps {

/// The name `-` writes to standard output.
inline constexpr const char* kStdoutName = "-";

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  [[nodiscard]] bool is_open() const;
  std::ostream& stream();
  /// Flushes, closes and renames onto the target. False (with `error`) on failure.
  bool commit(std::string& error);
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temp_;  ///< empty when writing the target directly (`-`, a device, a pipe)
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `text` to `path` through an AtomicFile. False (with `error`
/// naming the file) when it cannot be opened, written or renamed.
bool write_file_atomically(const std::string& path, const std::string& text, std::string& error);

/// Writes `body` into `file` and commits it; false after printing why to
/// standard error.
bool finish_output(AtomicFile& file, const std::function<void(std::ostream&)>& body);

/// A command's output files, checked and opened before its work starts.
/// Invariant: error empty ⇔ every non-empty path of the request is open, in
/// `files` at its position (nullptr for an empty path).
struct OpenedOutputs {
  std::vector<std::unique_ptr<AtomicFile>> files;
  std::string error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

/// Refuses two inputs that are `-` (standard input can be read once), an
/// output that is one of `inputs` or another output (the same
/// file, whatever the names: compared by device and inode, or by canonical
/// path before it exists), more than one `-`, and an output that cannot be
/// created now; then opens each. Empty paths are skipped.
[[nodiscard]] OpenedOutputs open_outputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

/// The same check without opening (for outputs a command writes later by
/// other means, such as a folder of its own): an error text, or empty.
[[nodiscard]] std::string output_conflict(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

}  // namespace coba::apps
