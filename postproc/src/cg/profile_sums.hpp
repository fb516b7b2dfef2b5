// Accumulation of phase-resolved depth profiles (SPEC.md 3-4). Each frame adds, per
// (phase bin, depth bin), sums that are already divided by the bin volume V = Lx Ly dz:
// exact sphere-slab volume, centre counts, mass, momentum, momentum flux, branch-split
// contact virial, method-of-planes traction and contact counts. Sums are kept per
// block (one vibration cycle, or a fixed number of frames), so that every field gets a
// block-averaging standard error.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cg/phase.hpp"
#include "cg/slab.hpp"
#include "io/frames.hpp"

namespace chutepost {

struct BinSums {
  double volume = 0;                      // sum V_ik / V
  double count = 0, mass = 0, radius = 0; // over centres in the bin (radius: sum r / V)
  std::array<double, 3> mv{};             // sum m v / V
  std::array<double, 9> mvv{};            // sum m v_a v_b / V
  std::array<double, 9> contact{};        // sum w b_a f_b / V (branch split)
  std::array<double, 3> mop{};            // plane-averaged traction sum (F - m g)_b / (Lx Ly)
  double fz = 0, force_mass = 0; // sum F_z / V (gravity in) and sum m / V, centres with forces
  double contacts = 0;           // contacts of the flow particles centred here
  double samples = 0;            // particle centres (not divided by V)
  void add(const BinSums &o);
};

struct BlockSums {
  std::vector<BinSums> bins;          // nphase * nbins, phase-major
  std::vector<double> frames;         // per phase
  std::vector<double> contact_frames; // per phase: frames with contact data
};

// How the base moves: where z = 0 of the depth frame is in each frame.
enum class BaseMotion { None, Analytic, Atoms };

struct ProfileSettings {
  DepthBins bins;
  std::array<double, 3> gravity{0, 0, -1}; // acceleration of gravity, g units
  double base_top = 4.0;                   // z of the depth origin with the base at rest
  BaseMotion motion = BaseMotion::None;
  double amplitude = 0.0;            // analytic motion: A sin(2 pi phi)
  double base_rest_z = 0.0;          // atoms motion: mean z of base atoms at rest
  std::vector<int> flow_types;       // atom types that are flow particles
  std::int64_t frames_per_block = 1; // unvibrated runs: frames per blocking unit
  std::size_t max_blocks = 512;      // beyond: adjacent blocks are merged
};

// z of the depth origin in this frame: the base top shifted by the base's displacement.
double depth_origin(const ProfileSettings &s, const PhaseClock &clock, const AtomFrame &atoms);
bool is_flow_type(const ProfileSettings &s, int type);

class ProfileAccumulator {
public:
  ProfileAccumulator(ProfileSettings s, PhaseClock clock);

  // Adds one frame. contacts may be null (no contact dump for this frame); walls are
  // wall contacts (mode mesh), may be null.
  void add(const AtomFrame &atoms, const ContactFrame *contacts, const ContactFrame *walls);

  const ProfileSettings &settings() const { return s_; }
  const PhaseClock &clock() const { return clock_; }
  std::size_t nbins() const { return nbins_; }
  const std::map<std::int64_t, BlockSums> &blocks() const { return blocks_; }
  std::int64_t block_length() const { return block_length_; } // cycles or frames per block
  std::uint64_t frames() const { return frames_; }
  // Flow volume (sum of sphere volumes) that fell below zmin, summed over frames.
  double volume_below() const { return volume_below_; }
  double volume_total() const { return volume_total_; }
  // Total contact virial sum b_a f_b of all contacts counted (per frame, summed).
  const std::array<double, 9> &virial_total() const { return virial_total_; }
  std::uint64_t contacts_unmatched() const { return unmatched_; }

private:
  bool is_flow(int type) const { return is_flow_type(s_, type); }
  void grow(std::size_t nbins);
  BlockSums &block_for(std::int64_t key);
  void merge_blocks();

  ProfileSettings s_;
  PhaseClock clock_;
  std::size_t nbins_ = 0;
  std::map<std::int64_t, BlockSums> blocks_;
  std::int64_t block_length_ = 1;
  std::uint64_t frames_ = 0;
  double volume_below_ = 0, volume_total_ = 0;
  std::array<double, 9> virial_total_{};
  std::uint64_t unmatched_ = 0;
  // scratch, reused frame to frame
  std::vector<std::array<double, 3>> mop_full_;
  std::vector<int> contact_count_;
};

} // namespace chutepost
