// Force-network statistics per phase bin and depth bin (SPEC.md 6, study figures 5 and
// 10), from atom frames and their contact frames. Contacts with base spheres or walls
// count for the flow particle. Per-frame values are averaged per block (vibration cycle,
// or frames_per_block frames) and carry the block-averaging standard error.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "cg/network_contacts.hpp"
#include "cg/profile_sums.hpp"

namespace chutepost {

// What one frame's network gives (scalars averaged over frames).
struct FrameNetwork {
  static constexpr std::size_t kCount = 22;
  static const std::array<const char *, kCount> &names();
  std::array<double, kCount> values{};
};

struct NetworkSettings {
  ProfileSettings profile; // bins, base height and motion, flow types
  double mu = 0.5;         // friction coefficient, for the sliding fraction
  double hist_min = 1e-3, hist_max = 1e2;
  int hist_bins = 50; // log-spaced bins of f_n / <f_n>
};

class NetworkAccumulator {
public:
  NetworkAccumulator(NetworkSettings s, PhaseClock clock);
  void add(const AtomFrame &atoms, const ContactFrame *contacts, const ContactFrame *walls);

  // One frame's statistics (also used by the tests).
  FrameNetwork analyse(const AtomFrame &atoms, const ContactFrame *contacts,
                       const ContactFrame *walls, std::vector<double> *hist = nullptr);

  // Per phase: frame-weighted means; SEs by the blocking analysis of the time series of
  // block means (cg/block_stats.hpp), with the block length (in accumulator blocks), the
  // blocks the SE came from and whether the plateau was reached.
  struct PhaseSummary {
    double frames = 0, blocks = 0;
    std::array<double, FrameNetwork::kCount> mean{}, se{}, block_len{}, block_count{}, plateau{};
  };
  std::vector<PhaseSummary> summary() const;
  // Per (phase, depth bin): contacts per frame, mean f_n, strong fraction, coordination.
  struct DepthRow {
    double contacts = 0, fn_sum = 0, strong = 0, particles = 0, particle_contacts = 0;
  };
  const std::vector<std::vector<DepthRow>> &depth() const { return depth_; }
  const std::vector<std::vector<double>> &histogram() const { return hist_; }
  double phase_frames(int p) const { return phase_frames_[static_cast<std::size_t>(p)]; }
  // The picture of the study's figures 5 and 10 (out/network_segments) is one frame per
  // phase, and a representative one: the frame whose total normal force is nearest the
  // mean over that phase's frames. A single frame's contacts swing widely (the weakly
  // damped bed rings: in the paper scene's 19 degree f = 0.1 case from 3000 to 19000
  // contacts between frames of the same phase), so the last frame could show a network
  // half empty at the phase that carries the largest mean force.
  // Per phase the step of that frame, -1 where the phase has none; after every add().
  std::vector<std::int64_t> representative_steps() const;
  // Keeps a frame (one of representative_steps(), read again) for its phase's picture.
  void keep_picture(const AtomFrame &atoms, const ContactFrame *contacts,
                    const ContactFrame *walls);
  struct PictureFrame {
    std::int64_t step = -1;
    std::vector<NetworkContact> contacts;
    double z0 = 0;
    Box box;
  };
  const std::vector<PictureFrame> &pictures() const { return pictures_; }
  const NetworkSettings &settings() const { return s_; }
  int nphase() const { return clock_.nphase(); }

private:
  NetworkSettings s_;
  PhaseClock clock_;
  std::uint64_t frames_ = 0;
  // per block key and phase: frames and sums of the per-frame values
  std::map<std::int64_t, std::vector<std::pair<double, std::array<double, FrameNetwork::kCount>>>>
      blocks_;
  std::vector<std::vector<DepthRow>> depth_; // [phase][bin]
  std::vector<std::vector<double>> hist_;    // [phase][bin] counts
  std::vector<double> phase_frames_;
  std::vector<std::vector<std::pair<std::int64_t, double>>> loads_; // [phase]: step, sum f_n
  std::vector<PictureFrame> pictures_;
  double z0_ = 0; // depth origin of the frame being analysed
  int phase_ = 0;

  FrameNetwork frame_statistics(const std::vector<NetworkContact> &cs, const FlowSet &flow,
                                std::vector<double> *hist, std::vector<int> &count,
                                std::vector<bool> &is_strong) const;
  void add_depth_rows(const std::vector<NetworkContact> &cs, const FlowSet &flow,
                      const std::vector<int> &count, const std::vector<bool> &is_strong);
};

} // namespace chutepost
