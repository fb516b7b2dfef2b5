#include "cg/profile_sums.hpp"

#include "cg/flow_contacts.hpp"
#include "cg/frame_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace chutepost {
namespace {

template <std::size_t N> void add_to(std::array<double, N> &a, const std::array<double, N> &b) {
  for (std::size_t k = 0; k < N; ++k) {
    a[k] += b[k];
  }
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

} // namespace

void BinSums::add(const BinSums &o) {
  volume += o.volume;
  count += o.count;
  mass += o.mass;
  radius += o.radius;
  contacts += o.contacts;
  samples += o.samples;
  add_to(mv, o.mv);
  add_to(mvv, o.mvv);
  add_to(contact, o.contact);
  add_to(mop, o.mop);
  fz += o.fz;
  force_mass += o.force_mass;
}

ProfileAccumulator::ProfileAccumulator(ProfileSettings s, PhaseClock clock)
    : s_(std::move(s)), clock_(clock) {}

bool is_flow_type(const ProfileSettings &s, int type) {
  return std::find(s.flow_types.begin(), s.flow_types.end(), type) != s.flow_types.end();
}

double depth_origin(const ProfileSettings &s, const PhaseClock &clock, const AtomFrame &atoms) {
  switch (s.motion) {
  case BaseMotion::None:
    return s.base_top;
  case BaseMotion::Analytic:
    return s.base_top +
           s.amplitude * std::sin(2.0 * std::numbers::pi * clock.phase(atoms.header.step));
  case BaseMotion::Atoms: {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      if (!is_flow_type(s, atoms.type[i])) {
        sum += atoms.z[i];
        ++n;
      }
    }
    return s.base_top + (n > 0 ? sum / static_cast<double>(n) - s.base_rest_z : 0.0);
  }
  }
  return s.base_top;
}

void ProfileAccumulator::grow(std::size_t nbins) {
  if (nbins <= nbins_) {
    return;
  }
  nbins = std::max(nbins, nbins_ + 8);
  const auto np = static_cast<std::size_t>(clock_.nphase());
  for (auto &[key, b] : blocks_) {
    std::vector<BinSums> wider(np * nbins);
    for (std::size_t p = 0; p < np; ++p) {
      std::copy_n(b.bins.begin() + static_cast<long>(p * nbins_), nbins_,
                  wider.begin() + static_cast<long>(p * nbins));
    }
    b.bins = std::move(wider);
  }
  nbins_ = nbins;
}

BlockSums &ProfileAccumulator::block_for(std::int64_t key) {
  auto it = blocks_.find(key);
  if (it == blocks_.end()) {
    const auto np = static_cast<std::size_t>(clock_.nphase());
    BlockSums b;
    b.bins.resize(np * nbins_);
    b.frames.assign(np, 0.0);
    b.contact_frames.assign(np, 0.0);
    it = blocks_.emplace(key, std::move(b)).first;
  }
  return it->second;
}

void ProfileAccumulator::merge_blocks() {
  // Flyvbjerg-Petersen blocking: pairs of adjacent blocks become one, block length x 2.
  std::map<std::int64_t, BlockSums> merged;
  for (auto &[key, b] : blocks_) {
    auto [it, fresh] = merged.try_emplace(floor_div(key, 2), std::move(b));
    if (!fresh) {
      for (std::size_t k = 0; k < it->second.bins.size(); ++k) {
        it->second.bins[k].add(b.bins[k]);
      }
      for (std::size_t p = 0; p < it->second.frames.size(); ++p) {
        it->second.frames[p] += b.frames[p];
        it->second.contact_frames[p] += b.contact_frames[p];
      }
    }
  }
  blocks_ = std::move(merged);
  block_length_ *= 2;
}

void ProfileAccumulator::add(const AtomFrame &atoms, const ContactFrame *contacts,
                             const ContactFrame *walls) {
  const std::int64_t step = atoms.header.step;
  const int p = clock_.bin(step);
  const std::int64_t unit = clock_.vibrated()
                                ? clock_.cycle(step)
                                : static_cast<std::int64_t>(frames_) / s_.frames_per_block;
  ++frames_;
  const DepthBins &bins = s_.bins;
  const double z0 = depth_origin(s_, clock_, atoms);
  const Box &box = atoms.header.box;
  const double area = box.length(0) * box.length(1);
  const double invV = 1.0 / (area * bins.dz);

  // bins must reach the highest particle before the block is laid out
  long top = -1;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    if (is_flow(atoms.type[i])) {
      top = std::max(top, bins.index(atoms.z[i] - z0 + atoms.radius[i]));
    }
  }
  grow(static_cast<std::size_t>(std::max(top + 1, 1L)));
  BlockSums &B = block_for(floor_div(unit, block_length_));
  BinSums *S = B.bins.data() + static_cast<std::size_t>(p) * nbins_;
  B.frames[static_cast<std::size_t>(p)] += 1.0;

  IdIndex index(atoms.id);
  contact_count_.assign(atoms.size(), 0);
  mop_full_.assign(nbins_, Vec3{0, 0, 0});
  const std::array<double, 3> &g = s_.gravity;

  for (std::size_t i = 0; i < atoms.size(); ++i) {
    if (!is_flow(atoms.type[i])) {
      continue;
    }
    const double zd = atoms.z[i] - z0, r = atoms.radius[i], m = atoms.mass[i];
    volume_total_ += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    if (zd - r < bins.zmin) {
      volume_below_ += sphere_slab_volume(zd, r, zd - r, bins.zmin);
    }
    const long k_hi = bins.index(zd + r);
    for (long k = std::max(bins.index(zd - r), 0L); k <= k_hi; ++k) {
      S[k].volume += sphere_slab_volume(zd, r, bins.lo(k), bins.hi(k)) * invV;
    }
    const long kc = bins.index(zd);
    if (kc < 0) {
      continue;
    }
    BinSums &c = S[kc];
    const Vec3 v{atoms.vx[i], atoms.vy[i], atoms.vz[i]};
    c.count += invV;
    c.samples += 1.0;
    c.mass += m * invV;
    c.radius += r * invV;
    for (int a = 0; a < 3; ++a) {
      c.mv[a] += m * v[a] * invV;
      for (int b = 0; b < 3; ++b) {
        c.mvv[3 * a + b] += m * v[a] * v[b] * invV;
      }
    }
    if (atoms.has_force) {
      // the bin's acceleration straight from the forces (gravity included), beside the
      // phase derivative of u_z (chutepost balance compares the two)
      c.fz += atoms.fz[i] * invV;
      c.force_mass += m * invV;
      // method of planes: the contact force on i, F_i - m_i g, pushes every plane below
      const Vec3 f{atoms.fx[i] - m * g[0], atoms.fy[i] - m * g[1], atoms.fz[i] - m * g[2]};
      const double w = (zd - bins.lo(kc)) / bins.dz;
      for (int b = 0; b < 3; ++b) {
        c.mop[b] += w * f[b] / area;
        mop_full_[static_cast<std::size_t>(kc)][b] += f[b] / area;
      }
    }
  }
  if (atoms.has_force) {
    Vec3 above{0, 0, 0};
    for (long k = static_cast<long>(nbins_) - 1; k >= 0; --k) {
      for (int b = 0; b < 3; ++b) {
        S[k].mop[b] += above[b];
        above[b] += mop_full_[static_cast<std::size_t>(k)][b];
      }
    }
  }

  // Branch-split contact virial: b points to the flow particle i, f is the force on it.
  auto add_branch = [&](const Vec3 &b, const Vec3 &f, double z_from, double z_to) {
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) {
        virial_total_[3 * a + c] += b[a] * f[c];
      }
    }
    split_branch(z_from - z0, z_to - z0, bins, [&](long k, double w) {
      if (k >= static_cast<long>(nbins_)) {
        return;
      }
      for (int a = 0; a < 3; ++a) {
        for (int c = 0; c < 3; ++c) {
          S[k].contact[3 * a + c] += w * b[a] * f[c] * invV;
        }
      }
    });
  };
  // a base contact without a dumped contact point: on the line of centres, at the base
  // sphere's radius
  auto on_line_of_centres = [&](long flow, long base) {
    const Vec3 pf{atoms.x[flow], atoms.y[flow], atoms.z[flow]};
    const Vec3 pb{atoms.x[base], atoms.y[base], atoms.z[base]};
    const Vec3 d = min_image(pf, pb, box);
    const double t = atoms.radius[base] / (atoms.radius[flow] + atoms.radius[base]);
    return Vec3{pb[0] + t * d[0], pb[1] + t * d[1], pb[2] + t * d[2]};
  };
  if (contacts != nullptr) {
    B.contact_frames[static_cast<std::size_t>(p)] += 1.0;
  }
  unmatched_ += for_each_flow_contact(
      index, contacts, walls, [&](long i) { return is_flow(atoms.type[i]); },
      [&](const FlowContact &fc) {
        // the branch ends at the other flow particle's centre, else at the contact point
        const Vec3 end = fc.partner >= 0               ? fc.other
                         : fc.contact_point != nullptr ? *fc.contact_point
                                                       : on_line_of_centres(fc.flow, fc.base);
        add_branch(min_image(fc.centre, end, box), fc.force, end[2], fc.centre[2]);
        ++contact_count_[static_cast<std::size_t>(fc.flow)];
        if (fc.partner >= 0) {
          ++contact_count_[static_cast<std::size_t>(fc.partner)];
        }
      });
  if (contacts != nullptr || walls != nullptr) {
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      const long kc = bins.index(atoms.z[i] - z0);
      if (is_flow(atoms.type[i]) && kc >= 0 && kc < static_cast<long>(nbins_)) {
        S[kc].contacts += contact_count_[i] * invV;
      }
    }
  }
  if (blocks_.size() > s_.max_blocks) {
    merge_blocks();
  }
}

} // namespace chutepost
