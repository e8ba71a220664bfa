#include "coba/atomic_file.hpp"

#include "coba/io/input.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sys/stat.h>
#include <unistd.h>

namespace coba::apps {
namespace {

namespace fs = std::filesystem;

/// True when `path` exists and is not a regular file (a device, a pipe, ...).
bool special_target(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

/// Whether two paths name one file: by device and inode when both exist,
/// else by their canonical spelling.
bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  const bool ea = ::stat(a.c_str(), &sa) == 0, eb = ::stat(b.c_str(), &sb) == 0;
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;
  std::error_code ec1, ec2;
  const fs::path ca = fs::weakly_canonical(a, ec1), cb = fs::weakly_canonical(b, ec2);
  return !ec1 && !ec2 && ca == cb;
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_ == kStdoutName) return;
  if (special_target(path_)) {
    out_.open(path_, std::ios::binary);
    return;
  }
  temp_ = path_ + ".tmp." + std::to_string(::getpid());
  out_.open(temp_, std::ios::binary);
}

AtomicFile::~AtomicFile() {
  if (!committed_ && !temp_.empty()) {
    out_.close();
    std::remove(temp_.c_str());
  }
}

bool AtomicFile::is_open() const { return path_ == kStdoutName || out_.is_open(); }

std::ostream& AtomicFile::stream() { return path_ == kStdoutName ? std::cout : out_; }

bool AtomicFile::commit(std::string& error) {
  std::ostream& out = stream();
  out.flush();
  if (!out) {
    error = "cannot write " + (temp_.empty() ? path_ : temp_);
    return false;
  }
  if (temp_.empty()) {
    committed_ = true;
    return true;
  }
  out_.close();
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    error = "cannot rename " + temp_ + " to " + path_ + ": " + std::strerror(errno);
    return false;
  }
  committed_ = true;
  return true;
}

bool write_file_atomically(const std::string& path, const std::string& text, std::string& error) {
  AtomicFile out(path);
  if (!out.is_open()) {
    error = path + ": cannot open for writing";
    return false;
  }
  out.stream() << text;
  return out.commit(error);
}

bool finish_output(AtomicFile& file, const std::function<void(std::ostream&)>& body) {
  body(file.stream());
  std::string error;
  if (!file.commit(error)) {
    std::cerr << "coba: " << error << '\n';
    return false;
  }
  return true;
}

std::string output_conflict(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  if (std::count(inputs.begin(), inputs.end(), io::kStdinName) > 1) {
    return "more than one input is `-` (standard input, which can be read once): give the others file names";
  }
  int to_stdout = 0;
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const std::string& out = outputs[k];
    if (out.empty()) continue;
    if (out == kStdoutName) {
      if (++to_stdout > 1) return "more than one output is `-` (standard output): give the others file names";
      continue;
    }
    if (special_target(out)) continue;  // /dev/null may be every output at once
    for (const std::string& in : inputs) {
      if (!in.empty() && in != io::kStdinName && same_file(in, out)) {
        return out + ": is the input " + (in == out ? "file" : in) +
               " as well: refusing to overwrite an input (choose another output file)";
      }
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (!outputs[j].empty() && outputs[j] != kStdoutName && same_file(outputs[j], out)) {
        return out + ": is also another output of this command (" + outputs[j] + "): give each output its own file";
      }
    }
  }
  return {};
}

OpenedOutputs open_outputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  OpenedOutputs result;
  result.error = output_conflict(inputs, outputs);
  if (!result.ok()) return result;
  for (const std::string& path : outputs) {
    if (path.empty()) {
      result.files.push_back(nullptr);
      continue;
    }
    auto file = std::make_unique<AtomicFile>(path);
    if (!file->is_open()) {
      std::error_code ec;
      const bool is_dir = std::filesystem::is_directory(path, ec);
      result.error = path + (is_dir ? ": is a directory, expected a file name" : ": cannot create it: " + std::string(std::strerror(errno)));
      result.files.clear();
      return result;
    }
    result.files.push_back(std::move(file));
  }
  return result;
}

}  // namespace coba::apps
