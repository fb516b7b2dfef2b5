#include "out/atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include "io/errors.hpp"

namespace chutepost {

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(getpid())) {
  const auto parent = std::filesystem::path(path_).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
  }
  out_.open(tmp_, std::ios::out | std::ios::trunc);
  if (!out_) {
    throw IoError(path_ + ": cannot write (temporary " + tmp_ + ")");
  }
  out_.precision(10);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) {
    throw IoError(path_ + ": write failed");
  }
  out_.close();
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    throw IoError(path_ + ": cannot rename " + tmp_ + " into place");
  }
  committed_ = true;
}

} // namespace chutepost
