// Outputs are written atomically: to a temporary file beside the target, then renamed,
// so that a reader never sees half a file and an interrupted run leaves none.
#pragma once

#include <fstream>
#include <string>

namespace chutepost {

class AtomicFile {
public:
  explicit AtomicFile(std::string path);
  ~AtomicFile(); // removes the temporary file unless commit() was called
  AtomicFile(const AtomicFile &) = delete;
  AtomicFile &operator=(const AtomicFile &) = delete;
  std::ostream &stream() { return out_; }
  void commit(); // flush, close, rename; throws IoError
  const std::string &path() const { return path_; }

private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

} // namespace chutepost
