#include "app/paired_frames.hpp"

#include <filesystem>
#include <optional>

#include "io/dump_series.hpp"
#include "io/prefetch.hpp"
#include "out/progress.hpp"

namespace fs = std::filesystem;

namespace chutepost {
namespace {

using AtomReader = Prefetcher<AtomFrame, AtomSeries>;
using ContactReader = Prefetcher<ContactFrame, ContactSeries>;

// Frames of a contact series before `step` have no atom frame; true when the series has
// the frame of `step`.
bool partner(std::optional<ContactReader> &reader, const ContactFrame *&f, std::int64_t step,
             std::vector<std::int64_t> &unpaired) {
  while (f != nullptr && f->header.step < step) {
    unpaired.push_back(f->header.step);
    f = reader->next();
  }
  return f != nullptr && f->header.step == step;
}

std::string summarize_steps(const std::vector<std::int64_t> &steps) {
  std::string s;
  for (std::size_t k = 0; k < steps.size() && k < 10; ++k) {
    s += (k ? " " : "") + std::to_string(steps[k]);
  }
  return steps.size() > 10 ? s + " ..." : s;
}

} // namespace

PairingReport for_each_paired_frame(const ResolvedInputs &r, const PhaseClock &clock, double from,
                                    const std::string &label, const FrameVisitor &visit) {
  AtomSeries atoms = atom_series(r.atoms, r.atom_options);
  std::optional<ContactSeries> contacts, walls;
  if (!r.contacts.empty()) {
    contacts.emplace(contact_series(r.contacts, r.pair_layout));
  }
  if (!r.walls.empty()) {
    walls.emplace(contact_series(r.walls, r.wall_layout));
  }
  std::uint64_t total_bytes = 0;
  for (const auto *list : {&r.atoms, &r.contacts, &r.walls}) {
    for (const auto &f : *list) {
      std::error_code ec;
      total_bytes += fs::file_size(f, ec);
    }
  }
  Progress progress(label, total_bytes, r.atoms.size() + r.contacts.size() + r.walls.size());
  PairingReport report;
  std::vector<std::int64_t> no_contacts, no_walls, unpaired_contacts, unpaired_walls;
  {
    AtomReader atom_reader(atoms);
    std::optional<ContactReader> contact_reader, wall_reader;
    if (contacts) {
      contact_reader.emplace(*contacts);
    }
    if (walls) {
      wall_reader.emplace(*walls);
    }
    const ContactFrame *cf = contact_reader ? contact_reader->next() : nullptr;
    const ContactFrame *wf = wall_reader ? wall_reader->next() : nullptr;
    while (const AtomFrame *af = atom_reader.next()) {
      const std::int64_t step = af->header.step;
      const bool c_ok = contact_reader && partner(contact_reader, cf, step, unpaired_contacts);
      const bool w_ok = wall_reader && partner(wall_reader, wf, step, unpaired_walls);
      if (clock.time(step) < from) {
        ++report.skipped_before_from;
      } else if (contact_reader && !c_ok) {
        no_contacts.push_back(step);
      } else if (wall_reader && !w_ok) {
        no_walls.push_back(step);
      } else {
        if (report.used++ == 0) {
          report.first_step = step;
        }
        report.last_step = step;
        visit(*af, c_ok ? cf : nullptr, w_ok ? wf : nullptr);
      }
      if (c_ok) { // consumed: move on
        cf = contact_reader->next();
      }
      if (w_ok) {
        wf = wall_reader->next();
      }
      progress.update(
          atom_reader.bytes_done() + (contact_reader ? contact_reader->bytes_done() : 0) +
              (wall_reader ? wall_reader->bytes_done() : 0),
          atom_reader.files_done() + (contact_reader ? contact_reader->files_done() : 0),
          report.used);
    }
    for (; cf != nullptr; cf = contact_reader->next()) {
      unpaired_contacts.push_back(cf->header.step);
    }
    for (; wf != nullptr; wf = wall_reader->next()) {
      unpaired_walls.push_back(wf->header.step);
    }
  }
  progress.finish();
  report.warnings = atoms.warnings();
  for (const auto *s : {&contacts, &walls}) {
    if (*s) {
      report.warnings.insert(report.warnings.end(), (*s)->warnings().begin(),
                             (*s)->warnings().end());
    }
  }
  auto note = [&](const std::vector<std::int64_t> &steps, const std::string &what) {
    if (!steps.empty()) {
      report.warnings.push_back(std::to_string(steps.size()) + " " + what + ": steps " +
                                summarize_steps(steps));
    }
  };
  note(no_contacts, "atom frames without a contact frame were skipped");
  note(no_walls, "atom frames without a wall contact frame were skipped");
  note(unpaired_contacts, "contact frames without an atom frame were ignored");
  note(unpaired_walls, "wall contact frames without an atom frame were ignored");
  return report;
}

} // namespace chutepost
