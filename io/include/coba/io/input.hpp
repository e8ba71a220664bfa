// Opening what a user names as an input, guarded so that no input can hang a
// command or exhaust its memory: `-` is standard input; a directory, a missing
// or unreadable file is an error naming it; a stream stops, with an error, at
// the first byte that cannot belong to the expected format (so /dev/zero or
// /dev/urandom fail at once) and at the input size limit.
//
// The limit is max_input_bytes(): 512 MiB unless the environment variable
// COBA_MAX_INPUT_BYTES gives another (a number of bytes, optionally with a
// K, M or G suffix). docs/limits.md documents both.
#pragma once

#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <string_view>

#include "coba/io/input_error.hpp"

namespace coba::io {

/// What the first bytes of an input must look like.
enum class Expect {
  Json,  ///< a JSON text: its first byte after white space can start a JSON value
  Text,  ///< a line-based text format (GQR, proofs, certificates)
};

/// The name `-` reads as standard input.
inline constexpr std::string_view kStdinName = "-";
/// How standard input is named in messages.
inline constexpr std::string_view kStdinSource = "<stdin>";

/// The input size limit in bytes (COBA_MAX_INPUT_BYTES, else 512 MiB).
[[nodiscard]] std::uint64_t max_input_bytes();

/// The source name messages use for `path` (`<stdin>` for `-`).
[[nodiscard]] std::string source_name(std::string_view path);

/// An input opened for reading through the guards above. Invariant: stream()
/// delivers only bytes that passed the guards; once a guard trips the stream
/// ends and error() says why (a reader that then fails should report error(),
/// not its own "unexpected end").
class InputFile {
 public:
  InputFile(const std::string& path, Expect expect, std::uint64_t max_bytes = max_input_bytes());
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// False when the input could not be opened or a guard tripped.
  [[nodiscard]] bool ok() const;
  /// The open or guard error (empty while ok()).
  [[nodiscard]] const InputError& error() const;
  std::istream& stream();
  /// Appends what is left of the input to `out`, in whole chunks (faster
  /// than reading stream() byte by byte).
  void read_rest(std::string& out);
  /// The input's size when it is a regular file (0 otherwise).
  [[nodiscard]] std::uint64_t size_hint() const;

 private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
  std::istream stream_;
};

/// A whole input in memory. Invariant: error.empty() ⇔ text holds all of it.
struct InputText {
  std::string text;
  InputError error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

/// Reads all of `path` (`-`: standard input) through the guards.
[[nodiscard]] InputText read_input(const std::string& path, Expect expect, std::uint64_t max_bytes = max_input_bytes());

}  // namespace coba::io
