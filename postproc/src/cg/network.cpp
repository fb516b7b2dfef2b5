#include "cg/network.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numeric>

#include "cg/block_stats.hpp"
#include "cg/frame_geometry.hpp"
#include "cg/network_contacts.hpp"

namespace chutepost {
namespace {

enum : std::size_t {
  kContacts,
  kMeanFn,
  kStrong,
  kCoord,
  kRattlers,
  kOne,
  kBinary,
  kSliding,
  kFabricXX,
  kFabricYY,
  kFabricZZ,
  kFabricXZ,
  kEig1,
  kEig2,
  kEig3,
  kAniso,
  kAnisoForce,
  kCluster,
  kSpans,
  kStrongCluster,
  kStrongSpans,
  kFlow
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct UnionFind {
  std::vector<long> parent, size;
  explicit UnionFind(std::size_t n) : parent(n), size(n, 1) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  long find(long a) {
    while (parent[a] != a) {
      a = parent[a] = parent[parent[a]];
    }
    return a;
  }
  void join(long a, long b) {
    a = find(a);
    b = find(b);
    if (a == b) {
      return;
    }
    if (size[a] < size[b]) {
      std::swap(a, b);
    }
    parent[b] = a;
    size[a] += size[b];
  }
};

// Largest cluster (fraction of the flow particles) and whether it spans the bed: it
// touches the base (a member has a base contact) and the free surface (a member within
// 1.5 d of the highest flow particle).
std::pair<double, double> largest_cluster(const std::vector<NetworkContact> &cs,
                                          const FlowSet &flow, const std::vector<bool> &use) {
  UnionFind uf(flow.size());
  std::vector<char> base(flow.size(), 0);
  for (std::size_t c = 0; c < cs.size(); ++c) {
    if (!use[c]) {
      continue;
    }
    if (cs[c].j >= 0) {
      uf.join(cs[c].i, cs[c].j);
    } else {
      base[static_cast<std::size_t>(cs[c].i)] = 1;
    }
  }
  std::map<long, std::array<double, 3>> clusters; // size, touches base, reaches top
  for (std::size_t a = 0; a < flow.size(); ++a) {
    auto &c = clusters[uf.find(static_cast<long>(a))];
    c[0] += 1;
    c[1] = std::max<double>(c[1], base[a]);
    c[2] = std::max<double>(c[2], flow.depth[a] >= flow.zmax - 1.5 ? 1.0 : 0.0);
  }
  double best = 0, spans = 0;
  for (const auto &[root, c] : clusters) {
    if (c[0] > best) {
      best = c[0];
      spans = c[1] * c[2];
    }
  }
  return {flow.empty() ? kNaN : best / static_cast<double>(flow.size()), spans};
}

// Fabric <n n> (components and eigenvalues, descending), its anisotropy and that of the
// f_n-weighted fabric; NaN without contacts.
void fabric_values(Eigen::Matrix3d fabric, Eigen::Matrix3d fabric_f, double ncs, double fn_sum,
                   std::array<double, FrameNetwork::kCount> &v) {
  if (ncs <= 0) {
    for (std::size_t k = kFabricXX; k <= kAnisoForce; ++k) {
      v[k] = kNaN;
    }
    return;
  }
  fabric /= ncs;
  fabric_f /= fn_sum > 0 ? fn_sum : 1.0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(fabric), eig_f(fabric_f);
  const auto &l = eig.eigenvalues(); // ascending
  v[kFabricXX] = fabric(0, 0);
  v[kFabricYY] = fabric(1, 1);
  v[kFabricZZ] = fabric(2, 2);
  v[kFabricXZ] = fabric(0, 2);
  v[kEig1] = l(2);
  v[kEig2] = l(1);
  v[kEig3] = l(0);
  v[kAniso] = l(2) - l(0);
  v[kAnisoForce] = eig_f.eigenvalues()(2) - eig_f.eigenvalues()(0);
}

} // namespace

const std::array<const char *, FrameNetwork::kCount> &FrameNetwork::names() {
  static const std::array<const char *, kCount> n{"contacts",
                                                  "mean_fn",
                                                  "strong_fraction",
                                                  "coordination",
                                                  "rattler_fraction",
                                                  "one_contact_fraction",
                                                  "binary_fraction",
                                                  "sliding_fraction",
                                                  "fabric_xx",
                                                  "fabric_yy",
                                                  "fabric_zz",
                                                  "fabric_xz",
                                                  "fabric_eig1",
                                                  "fabric_eig2",
                                                  "fabric_eig3",
                                                  "anisotropy",
                                                  "anisotropy_force",
                                                  "largest_cluster",
                                                  "cluster_spans",
                                                  "largest_strong_cluster",
                                                  "strong_cluster_spans",
                                                  "flow_particles"};
  return n;
}

NetworkAccumulator::NetworkAccumulator(NetworkSettings s, PhaseClock clock)
    : s_(std::move(s)), clock_(clock), depth_(static_cast<std::size_t>(clock.nphase())),
      hist_(static_cast<std::size_t>(clock.nphase()),
            std::vector<double>(static_cast<std::size_t>(s_.hist_bins), 0.0)),
      phase_frames_(static_cast<std::size_t>(clock.nphase()), 0.0),
      loads_(static_cast<std::size_t>(clock.nphase())),
      pictures_(static_cast<std::size_t>(clock.nphase())) {}

FrameNetwork NetworkAccumulator::analyse(const AtomFrame &atoms, const ContactFrame *contacts,
                                         const ContactFrame *walls, std::vector<double> *hist) {
  const ProfileSettings &ps = s_.profile;
  z0_ = depth_origin(ps, clock_, atoms);
  const FlowSet flow = flow_set(atoms, ps, z0_);
  std::vector<NetworkContact> cs = frame_contacts(atoms, contacts, walls, flow, z0_);
  std::vector<int> count;
  std::vector<bool> is_strong;
  FrameNetwork out = frame_statistics(cs, flow, hist, count, is_strong);
  add_depth_rows(cs, flow, count, is_strong);
  return out;
}

void NetworkAccumulator::keep_picture(const AtomFrame &atoms, const ContactFrame *contacts,
                                      const ContactFrame *walls) {
  const double z0 = depth_origin(s_.profile, clock_, atoms);
  const FlowSet flow = flow_set(atoms, s_.profile, z0);
  pictures_[static_cast<std::size_t>(clock_.bin(atoms.header.step))] = {
      atoms.header.step, frame_contacts(atoms, contacts, walls, flow, z0), z0, atoms.header.box};
}

std::vector<std::int64_t> NetworkAccumulator::representative_steps() const {
  std::vector<std::int64_t> out;
  for (const auto &frames : loads_) {
    double mean = 0;
    for (const auto &[step, load] : frames) {
      mean += load / static_cast<double>(frames.size());
    }
    std::int64_t best = -1;
    double off = 0;
    for (const auto &[step, load] : frames) {
      if (best < 0 || std::fabs(load - mean) < off) {
        best = step;
        off = std::fabs(load - mean);
      }
    }
    out.push_back(best);
  }
  return out;
}

// The frame's scalars (names()): contact counts and forces, coordination, rattlers,
// binary and sliding contacts, fabric and its anisotropy, the largest clusters; also the
// contacts per flow particle and which contacts are strong (f_n above the mean).
FrameNetwork NetworkAccumulator::frame_statistics(const std::vector<NetworkContact> &cs,
                                                  const FlowSet &flow, std::vector<double> *hist,
                                                  std::vector<int> &count,
                                                  std::vector<bool> &is_strong) const {
  FrameNetwork out;
  auto &v = out.values;
  const double nflow = static_cast<double>(flow.size());
  count.assign(flow.size(), 0);
  double fn_sum = 0, ff = 0;
  for (const auto &c : cs) {
    fn_sum += c.fn;
    ++count[static_cast<std::size_t>(c.i)];
    if (c.j >= 0) {
      ++count[static_cast<std::size_t>(c.j)];
      ff += 1;
    }
  }
  const double ncs = static_cast<double>(cs.size());
  const double mean_fn = ncs > 0 ? fn_sum / ncs : kNaN;
  v[kContacts] = ncs;
  v[kFlow] = nflow;
  v[kMeanFn] = mean_fn;
  double strong = 0, binary = 0, sliding = 0;
  Eigen::Matrix3d fabric = Eigen::Matrix3d::Zero(), fabric_f = Eigen::Matrix3d::Zero();
  is_strong.assign(cs.size(), false);
  const std::vector<bool> all(cs.size(), true);
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const auto &c = cs[k];
    is_strong[k] = c.fn > mean_fn;
    strong += is_strong[k];
    if (c.j >= 0 && count[static_cast<std::size_t>(c.i)] == 1 &&
        count[static_cast<std::size_t>(c.j)] == 1) {
      binary += 1;
    }
    sliding += (s_.mu > 0 && c.fn > 0 && c.ft >= (1.0 - 1e-3) * s_.mu * c.fn) ? 1.0 : 0.0;
    const Eigen::Vector3d n(c.n[0], c.n[1], c.n[2]);
    fabric += n * n.transpose();
    fabric_f += c.fn * n * n.transpose();
    if (hist != nullptr && mean_fn > 0 && c.fn > 0) {
      const double x = std::log(c.fn / mean_fn / s_.hist_min) / std::log(s_.hist_max / s_.hist_min);
      const long b = static_cast<long>(std::floor(x * s_.hist_bins));
      if (b >= 0 && b < s_.hist_bins) {
        (*hist)[static_cast<std::size_t>(b)] += 1;
      }
    }
  }
  v[kStrong] = ncs > 0 ? strong / ncs : kNaN;
  v[kCoord] = nflow > 0 ? (2 * ff + (ncs - ff)) / nflow : kNaN;
  double zero = 0, one = 0;
  for (const int n : count) {
    zero += n == 0;
    one += n == 1;
  }
  v[kRattlers] = nflow > 0 ? zero / nflow : kNaN;
  v[kOne] = nflow > 0 ? one / nflow : kNaN;
  v[kBinary] = ff > 0 ? binary / ff : kNaN;
  v[kSliding] = ncs > 0 ? sliding / ncs : kNaN;
  fabric_values(fabric, fabric_f, ncs, fn_sum, v);
  const auto [cl, sp] = largest_cluster(cs, flow, all);
  const auto [scl, ssp] = largest_cluster(cs, flow, is_strong);
  v[kCluster] = cl;
  v[kSpans] = sp;
  v[kStrongCluster] = scl;
  v[kStrongSpans] = ssp;
  return out;
}

// Per depth bin of the current phase: contacts (by contact point) and particles (by centre).
void NetworkAccumulator::add_depth_rows(const std::vector<NetworkContact> &cs, const FlowSet &flow,
                                        const std::vector<int> &count,
                                        const std::vector<bool> &is_strong) {
  auto &rows = depth_[static_cast<std::size_t>(phase_)];
  const DepthBins &bins = s_.profile.bins;
  auto row = [&](double z) -> DepthRow * {
    const long k = bins.index(z);
    if (k < 0) {
      return nullptr;
    }
    if (static_cast<std::size_t>(k) >= rows.size()) {
      rows.resize(static_cast<std::size_t>(k) + 1);
    }
    return &rows[static_cast<std::size_t>(k)];
  };
  for (std::size_t k = 0; k < cs.size(); ++k) {
    if (DepthRow *r = row(cs[k].z)) {
      r->contacts += 1;
      r->fn_sum += cs[k].fn;
      r->strong += is_strong[k];
    }
  }
  for (std::size_t a = 0; a < flow.size(); ++a) {
    if (DepthRow *r = row(flow.depth[a])) {
      r->particles += 1;
      r->particle_contacts += count[a];
    }
  }
}

void NetworkAccumulator::add(const AtomFrame &atoms, const ContactFrame *contacts,
                             const ContactFrame *walls) {
  const std::int64_t step = atoms.header.step;
  phase_ = clock_.bin(step);
  const std::int64_t key = clock_.vibrated()
                               ? clock_.cycle(step)
                               : static_cast<std::int64_t>(frames_) / s_.profile.frames_per_block;
  ++frames_;
  const FrameNetwork f = analyse(atoms, contacts, walls, &hist_[static_cast<std::size_t>(phase_)]);
  phase_frames_[static_cast<std::size_t>(phase_)] += 1;
  const double ncs = f.values[kContacts];
  loads_[static_cast<std::size_t>(phase_)].emplace_back(step,
                                                        ncs > 0 ? ncs * f.values[kMeanFn] : 0.0);
  auto &blk = blocks_[key];
  blk.resize(static_cast<std::size_t>(clock_.nphase()));
  auto &[n, sums] = blk[static_cast<std::size_t>(phase_)];
  n += 1;
  for (std::size_t k = 0; k < FrameNetwork::kCount; ++k) {
    sums[k] += f.values[k]; // NaN stays NaN: that block's value is then left out
  }
}

std::vector<NetworkAccumulator::PhaseSummary> NetworkAccumulator::summary() const {
  const auto np = static_cast<std::size_t>(clock_.nphase());
  std::vector<PhaseSummary> out(np);
  for (std::size_t p = 0; p < np; ++p) {
    auto &ph = out[p];
    for (std::size_t k = 0; k < FrameNetwork::kCount; ++k) {
      // the blocks of this phase in time order (blocks_ is keyed by time); a block whose
      // value is not finite (NaN in one of its frames) is left out of this value only
      std::vector<double> series;
      double total = 0, frames = 0;
      for (const auto &[key, blk] : blocks_) {
        if (p >= blk.size() || blk[p].first <= 0 || !std::isfinite(blk[p].second[k])) {
          continue;
        }
        series.push_back(blk[p].second[k] / blk[p].first);
        total += blk[p].second[k];
        frames += blk[p].first;
      }
      ph.mean[k] = frames > 0 ? total / frames : kNaN;
      const BlockingResult b = blocking_se(series);
      ph.se[k] = b.se;
      ph.block_len[k] = b.block_len;
      ph.block_count[k] = b.blocks;
      ph.plateau[k] = b.plateau ? 1.0 : 0.0;
    }
    for (const auto &[key, blk] : blocks_) {
      if (p < blk.size() && blk[p].first > 0) {
        ph.frames += blk[p].first;
        ph.blocks += 1;
      }
    }
  }
  return out;
}

} // namespace chutepost
