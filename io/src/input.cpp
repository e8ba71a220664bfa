#include "coba/io/input.hpp"
#include "coba/io/number.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <streambuf>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace coba::io {
namespace {

constexpr std::uint64_t kDefaultMaxInputBytes = 512ULL << 20U;
constexpr std::size_t kChunk = 1U << 16U;

/// Bytes that no coba input may hold: control characters other than white
/// space (JSON allows none outside strings, where they must be escaped). A
/// table, since every byte of every input is looked up.
constexpr std::array<bool, 256> kForbidden = [] {
  std::array<bool, 256> t{};
  for (int c = 0; c < 0x20; ++c) t[static_cast<std::size_t>(c)] = true;
  for (const char c : {'\t', '\n', '\r', '\f', '\v'}) t[static_cast<unsigned char>(c)] = false;
  t[0x7f] = true;
  return t;
}();

bool json_space(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

/// Bytes a JSON value can start with (objects, arrays, strings, numbers,
/// true/false/null), and the first byte of a UTF-8 byte-order mark.
bool json_start(unsigned char c) {
  return c == '{' || c == '[' || c == '"' || c == '-' || (c >= '0' && c <= '9') || c == 't' || c == 'f' || c == 'n' ||
         c == 0xEF;
}

std::string byte_text(unsigned char c) {
  if (c >= 0x21 && c < 0x7f) return fmt::format("'{}'", static_cast<char>(c));
  return fmt::format("byte 0x{:02x}", static_cast<unsigned>(c));
}

std::string size_text(std::uint64_t bytes) {
  if (bytes % (1ULL << 30U) == 0) return fmt::format("{} GiB", bytes >> 30U);
  if (bytes % (1ULL << 20U) == 0) return fmt::format("{} MiB", bytes >> 20U);
  if (bytes % (1ULL << 10U) == 0) return fmt::format("{} KiB", bytes >> 10U);
  return fmt::format("{} bytes", bytes);
}

}  // namespace

std::uint64_t max_input_bytes() {
  const char* env = std::getenv("COBA_MAX_INPUT_BYTES");
  if (env == nullptr || *env == '\0') return kDefaultMaxInputBytes;
  return parse_byte_size(env).value_or(kDefaultMaxInputBytes);
}

std::string source_name(std::string_view path) { return path == kStdinName ? std::string(kStdinSource) : std::string(path); }

/// Reads a file descriptor in chunks, checking each byte once as it arrives.
class InputFile::Buffer : public std::streambuf {
 public:
  Buffer(const std::string& path, Expect expect, std::uint64_t max_bytes)
      : expect_(expect), max_bytes_(max_bytes), data_(kChunk) {
    error_.source = source_name(path);
    if (path == kStdinName) {
      fd_ = STDIN_FILENO;
      owns_fd_ = false;
    } else {
      fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd_ < 0) {
        error_.message = fmt::format("cannot open: {}", std::strerror(errno));
        return;
      }
    }
    struct stat st {};
    if (::fstat(fd_, &st) == 0) {
      if (S_ISDIR(st.st_mode)) {
        error_.message = "is a directory, expected a file";
        return;
      }
      if (S_ISREG(st.st_mode)) {
        size_hint_ = static_cast<std::uint64_t>(st.st_size);
        if (size_hint_ > max_bytes_) trip_size();
      }
    }
  }
  ~Buffer() override {
    if (owns_fd_ && fd_ >= 0) ::close(fd_);
  }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  [[nodiscard]] const InputError& error() const { return error_; }
  [[nodiscard]] std::uint64_t size_hint() const { return size_hint_; }

  /// Appends the rest of the input to `out`, chunk by chunk (not byte by
  /// byte through the stream).
  void drain(std::string& out) {
    while (underflow() != traits_type::eof()) {
      out.append(gptr(), egptr());
      setg(egptr(), egptr(), egptr());
    }
  }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (!error_.empty() || fd_ < 0) return traits_type::eof();
    ssize_t n = 0;
    do {
      n = ::read(fd_, data_.data(), data_.size());
    } while (n < 0 && errno == EINTR);
    if (n < 0) {
      error_.message = fmt::format("cannot read: {}", std::strerror(errno));
      return traits_type::eof();
    }
    if (n == 0) return traits_type::eof();
    const std::size_t got = static_cast<std::size_t>(n);
    if (read_ + got > max_bytes_) {
      trip_size();
      return traits_type::eof();
    }
    const std::size_t good = check(got);
    read_ += good;
    if (good == 0) return traits_type::eof();
    setg(data_.data(), data_.data(), data_.data() + good);
    return traits_type::to_int_type(*gptr());
  }

 private:
  /// The length of the chunk's prefix that passed; trips at the first byte that did not.
  std::size_t check(std::size_t got) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data_.data());
    std::size_t k = 0;
    if (expect_ == Expect::Json && !started_) {
      while (k < got && json_space(bytes[k])) ++k;
      if (k < got) {
        started_ = true;
        if (!kForbidden[bytes[k]] && !json_start(bytes[k])) {
          count_lines(k);
          trip(fmt::format("{} cannot start a JSON document (expected '{{', '[' or another JSON value)", byte_text(bytes[k])));
          return k;
        }
      }
    }
    while (k < got && !kForbidden[bytes[k]]) ++k;
    count_lines(k);
    if (k < got) {
      trip(fmt::format("{} cannot appear in {} (binary data?)", byte_text(bytes[k]),
                       expect_ == Expect::Json ? "a JSON document" : "this text format"));
    }
    return k;
  }
  /// Lines ends seen in the chunk's first `n` bytes.
  void count_lines(std::size_t n) {
    line_ += static_cast<int>(std::count(data_.data(), data_.data() + n, '\n'));
  }
  void trip(std::string message) {
    error_.line = line_;
    error_.message = std::move(message);
  }
  void trip_size() {
    error_.line = 0;
    error_.message = fmt::format("larger than the input limit of {} (set COBA_MAX_INPUT_BYTES to raise it)",
                                 size_text(max_bytes_));
  }

  Expect expect_;
  std::uint64_t max_bytes_;
  std::vector<char> data_;
  int fd_ = -1;
  bool owns_fd_ = true;
  std::uint64_t size_hint_ = 0;
  std::uint64_t read_ = 0;
  int line_ = 1;
  bool started_ = false;
  InputError error_;
};

InputFile::InputFile(const std::string& path, Expect expect, std::uint64_t max_bytes)
    : buffer_(std::make_unique<Buffer>(path, expect, max_bytes)), stream_(buffer_.get()) {}

InputFile::~InputFile() = default;

bool InputFile::ok() const { return buffer_->error().empty(); }
const InputError& InputFile::error() const { return buffer_->error(); }
std::istream& InputFile::stream() { return stream_; }
std::uint64_t InputFile::size_hint() const { return buffer_->size_hint(); }
void InputFile::read_rest(std::string& out) { buffer_->drain(out); }

InputText read_input(const std::string& path, Expect expect, std::uint64_t max_bytes) {
  InputText result;
  InputFile in(path, expect, max_bytes);
  if (in.ok()) {
    result.text.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(in.size_hint(), max_bytes)));
    in.read_rest(result.text);
  }
  if (!in.ok()) {
    result.text.clear();
    result.error = in.error();
  }
  return result;
}

}  // namespace coba::io
