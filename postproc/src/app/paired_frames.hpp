// Streams the atom frames of a run with their contact and wall-contact frames, paired
// by timestep, parsed on worker threads ahead of the consumer. Frames that miss a
// partner are skipped and reported, never silently dropped.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "app/inputs.hpp"
#include "cg/phase.hpp"
#include "io/frames.hpp"

namespace chutepost {

struct PairingReport {
  std::uint64_t used = 0, skipped_before_from = 0;
  std::int64_t first_step = 0, last_step = 0;
  std::vector<std::string> warnings; // series warnings and unpaired frames
};

using FrameVisitor =
    std::function<void(const AtomFrame &, const ContactFrame *, const ContactFrame *)>;

// Calls visit for every atom frame at time >= from (clock.time) that has its partners.
// `label` names the progress line.
PairingReport for_each_paired_frame(const ResolvedInputs &r, const PhaseClock &clock, double from,
                                    const std::string &label, const FrameVisitor &visit);

} // namespace chutepost
