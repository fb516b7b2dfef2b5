#include "io/dump_series.hpp"

#include <algorithm>
#include <filesystem>
#include <fnmatch.h>

#include "io/errors.hpp"
#include "io/text_frame.hpp"

namespace fs = std::filesystem;

namespace chutepost {

std::vector<std::string> expand_inputs(const std::vector<std::string> &args) {
  std::vector<std::string> out;
  for (const auto &arg : args) {
    if (arg.find_first_of("*?[") == std::string::npos) {
      out.push_back(arg);
      continue;
    }
    const fs::path p(arg);
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    const std::string pattern = p.filename().string();
    std::vector<std::string> matched;
    std::error_code ec;
    for (const auto &entry : fs::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (fnmatch(pattern.c_str(), name.c_str(), 0) == 0) {
        matched.push_back((dir / name).string());
      }
    }
    if (matched.empty()) {
      throw UsageError("no file matches '" + arg + "'");
    }
    out.insert(out.end(), matched.begin(), matched.end());
  }
  return out;
}

std::vector<std::string>
order_by_first_step(const std::vector<std::string> &files,
                    const std::function<std::int64_t(const std::string &)> &first_step) {
  std::vector<std::pair<std::int64_t, std::string>> keyed;
  keyed.reserve(files.size());
  for (const auto &f : files) {
    keyed.emplace_back(first_step(f), f);
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto &a, const auto &b) { return a.first < b.first; });
  std::vector<std::string> out;
  out.reserve(keyed.size());
  for (auto &k : keyed) {
    out.push_back(std::move(k.second));
  }
  return out;
}

std::int64_t first_atom_step(const std::string &path, const AtomReadOptions &opt) {
  if (is_binary_dump(path)) {
    ByteSource src(path, 1 << 12);
    std::int64_t step = 0;
    if (!src.read_bytes(&step, sizeof step)) {
      throw InputError(path, "empty file: expected at least one frame");
    }
    return step;
  }
  (void)opt;
  ByteSource src(path, 1 << 16);
  FrameHeader h;
  if (!read_text_header(src, "ATOMS", "NUMBER OF ATOMS", h)) {
    throw InputError(path, "empty file: expected at least one frame");
  }
  return h.step;
}

std::int64_t first_contact_step(const std::string &path, const ContactLayout &) {
  ByteSource src(path, 1 << 16);
  FrameHeader h;
  if (!read_text_header(src, "ENTRIES", "NUMBER OF ENTRIES", h)) {
    throw InputError(path, "empty file: expected at least one frame");
  }
  return h.step;
}

AtomSeries atom_series(const std::vector<std::string> &files, const AtomReadOptions &opt) {
  auto ordered =
      order_by_first_step(files, [&](const std::string &f) { return first_atom_step(f, opt); });
  return AtomSeries(std::move(ordered),
                    [opt](const std::string &f) { return open_atom_dump(f, opt); });
}

ContactSeries contact_series(const std::vector<std::string> &files, const ContactLayout &layout) {
  auto ordered = order_by_first_step(
      files, [&](const std::string &f) { return first_contact_step(f, layout); });
  return ContactSeries(std::move(ordered), [layout](const std::string &f) {
    return std::make_unique<ContactReaderHandle>(std::make_unique<ContactDumpReader>(f, layout));
  });
}

} // namespace chutepost
