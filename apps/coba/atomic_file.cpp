#include "coba/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <unistd.h>

namespace coba::apps {

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temp_(path_ + ".tmp." + std::to_string(::getpid())), out_(temp_, std::ios::binary) {}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_.c_str());
  }
}

bool AtomicFile::commit(std::string& error) {
  out_.flush();
  if (!out_) {
    error = "cannot write " + temp_;
    return false;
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

}  // namespace coba::apps
