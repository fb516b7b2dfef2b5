#include "cg/network.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numeric>

#include "cg/frame_geometry.hpp"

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

// One contact seen from the flow particle(s): normal direction, force magnitudes,
// depth of the contact point.
struct Contact {
  long i = -1, j = -1; // flow particle indices (j = -1: base sphere or wall)
  Vec3 n{};            // unit normal
  double fn = 0, ft = 0, z = 0;
  Vec3 from{}, branch{}; // centre of flow particle i and the branch to it (min. image)
};

// Largest cluster (fraction of the flow particles) and whether it spans the bed: it
// touches the base (a member has a base contact) and the free surface (a member within
// 1.5 d of the highest flow particle).
std::pair<double, double> largest_cluster(const std::vector<Contact> &cs,
                                          const std::vector<long> &flow,
                                          const std::vector<double> &zd, double zmax,
                                          const std::vector<bool> &use) {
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
    c[2] = std::max<double>(c[2], zd[a] >= zmax - 1.5 ? 1.0 : 0.0);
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
      segments_(static_cast<std::size_t>(clock.nphase())) {}

FrameNetwork NetworkAccumulator::analyse(const AtomFrame &atoms, const ContactFrame *contacts,
                                         const ContactFrame *walls, std::vector<double> *hist) {
  const ProfileSettings &ps = s_.profile;
  z0_ = depth_origin(ps, clock_, atoms);
  const Box &box = atoms.header.box;
  // flow particles, compact indices
  std::vector<long> flow, slot(atoms.size(), -1);
  std::vector<double> zd;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    if (is_flow_type(ps, atoms.type[i])) {
      slot[i] = static_cast<long>(flow.size());
      flow.push_back(static_cast<long>(i));
      zd.push_back(atoms.z[i] - z0_);
    }
  }
  const double zmax = zd.empty() ? 0.0 : *std::max_element(zd.begin(), zd.end());
  const IdIndex index(atoms.id);
  std::vector<Contact> cs;
  auto add_contact = [&](long fi, long fj, const Vec3 &from, const Vec3 &branch, const Vec3 &f,
                         double zc) {
    const double len =
        std::sqrt(branch[0] * branch[0] + branch[1] * branch[1] + branch[2] * branch[2]);
    if (len <= 0) {
      return;
    }
    Contact c;
    c.i = fi;
    c.j = fj;
    c.n = {branch[0] / len, branch[1] / len, branch[2] / len};
    const double fn = f[0] * c.n[0] + f[1] * c.n[1] + f[2] * c.n[2];
    c.fn = std::fabs(fn);
    const Vec3 t{f[0] - fn * c.n[0], f[1] - fn * c.n[1], f[2] - fn * c.n[2]};
    c.ft = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    c.z = zc;
    c.from = from;
    c.branch = branch;
    cs.push_back(c);
  };
  if (contacts != nullptr) {
    for (std::size_t c = 0; c < contacts->size(); ++c) {
      const long i = index.find(contacts->id_i[c]), j = index.find(contacts->id_j[c]);
      if (i < 0 || j < 0) {
        continue;
      }
      const long si = slot[static_cast<std::size_t>(i)], sj = slot[static_cast<std::size_t>(j)];
      if (si < 0 && sj < 0) {
        continue;
      }
      const Vec3 &pi = contacts->pos_i[c], &pj = contacts->pos_j[c];
      const Vec3 b = min_image(pi, pj, box);
      const double zc = contacts->has_contact_point ? contacts->contact_point[c][2] - z0_
                                                    : 0.5 * (pi[2] + pj[2]) - z0_;
      if (si >= 0 && sj >= 0) {
        add_contact(si, sj, pi, b, contacts->force[c], zc);
      } else if (si >= 0) {
        add_contact(si, -1, pi, b, contacts->force[c], zc);
      } else {
        add_contact(sj, -1, pj, Vec3{-b[0], -b[1], -b[2]}, contacts->force[c], zc);
      }
    }
  }
  if (walls != nullptr) {
    for (std::size_t c = 0; c < walls->size(); ++c) {
      const long i = index.find(walls->id_i[c]);
      if (i >= 0 && slot[static_cast<std::size_t>(i)] >= 0) {
        add_contact(slot[static_cast<std::size_t>(i)], -1, walls->pos_i[c],
                    min_image(walls->pos_i[c], walls->contact_point[c], box), walls->force[c],
                    walls->contact_point[c][2] - z0_);
      }
    }
  }

  FrameNetwork out;
  auto &v = out.values;
  const double nflow = static_cast<double>(flow.size());
  std::vector<int> count(flow.size(), 0);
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
  std::vector<bool> is_strong(cs.size()), all(cs.size(), true);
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
  if (ncs > 0) {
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
  } else {
    for (std::size_t k = kFabricXX; k <= kAnisoForce; ++k) {
      v[k] = kNaN;
    }
  }
  const auto [cl, sp] = largest_cluster(cs, flow, zd, zmax, all);
  const auto [scl, ssp] = largest_cluster(cs, flow, zd, zmax, is_strong);
  v[kCluster] = cl;
  v[kSpans] = sp;
  v[kStrongCluster] = scl;
  v[kStrongSpans] = ssp;

  // the picture: half-branches from each flow centre (whole branches to the base)
  auto &seg = segments_[static_cast<std::size_t>(phase_)];
  seg.clear();
  for (const auto &c : cs) {
    const double h = c.j >= 0 ? 0.5 : 1.0;
    const double x1 = c.from[0], z1 = c.from[2] - z0_;
    seg.push_back({x1, z1, x1 - h * c.branch[0], z1 - h * c.branch[2], c.fn});
    if (c.j >= 0) {
      // the partner's centre, wrapped back into the periodic box
      const double L = box.length(0), xj = x1 - c.branch[0];
      const double x2 = xj - L * std::floor((xj - box.lo[0]) / L);
      const double z2 = z1 - c.branch[2];
      seg.push_back({x2, z2, x2 + 0.5 * c.branch[0], z2 + 0.5 * c.branch[2], c.fn});
    }
  }

  // per depth bin
  auto &rows = depth_[static_cast<std::size_t>(phase_)];
  const DepthBins &bins = ps.bins;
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
    if (DepthRow *r = row(zd[a])) {
      r->particles += 1;
      r->particle_contacts += count[a];
    }
  }
  return out;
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
    std::array<double, FrameNetwork::kCount> sum{}, sum2{}, nb{}, total{};
    double frames = 0;
    for (const auto &[key, blk] : blocks_) {
      if (p >= blk.size() || blk[p].first <= 0) {
        continue;
      }
      frames += blk[p].first;
      out[p].blocks += 1;
      for (std::size_t k = 0; k < FrameNetwork::kCount; ++k) {
        const double m = blk[p].second[k] / blk[p].first;
        if (std::isfinite(m)) {
          sum[k] += m;
          sum2[k] += m * m;
          nb[k] += 1;
          total[k] += blk[p].second[k];
        }
      }
    }
    out[p].frames = frames;
    for (std::size_t k = 0; k < FrameNetwork::kCount; ++k) {
      // mean over the frames of the finite blocks; error from the block means' scatter
      double fr = 0;
      for (const auto &[key, blk] : blocks_) {
        if (p < blk.size() && blk[p].first > 0 && std::isfinite(blk[p].second[k])) {
          fr += blk[p].first;
        }
      }
      out[p].mean[k] = fr > 0 ? total[k] / fr : kNaN;
      const double n = nb[k];
      out[p].se[k] =
          n >= 2 ? std::sqrt(std::max(0.0, (sum2[k] - sum[k] * sum[k] / n) / (n - 1)) / n) : kNaN;
    }
  }
  return out;
}

} // namespace chutepost
