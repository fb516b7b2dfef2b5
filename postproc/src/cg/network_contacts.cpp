#include "cg/network_contacts.hpp"

#include <algorithm>
#include <cmath>

namespace chutepost {

FlowSet flow_set(const AtomFrame &atoms, const ProfileSettings &s, double z0) {
  FlowSet f;
  f.slot.assign(atoms.size(), -1);
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    if (is_flow_type(s, atoms.type[i])) {
      f.slot[i] = static_cast<long>(f.atom.size());
      f.atom.push_back(static_cast<long>(i));
      f.depth.push_back(atoms.z[i] - z0);
    }
  }
  f.zmax = f.depth.empty() ? 0.0 : *std::max_element(f.depth.begin(), f.depth.end());
  return f;
}

namespace {

// Adds the contact of flow particle fi (and fj, or -1) with force f along branch.
void add_contact(std::vector<NetworkContact> &cs, long fi, long fj, const Vec3 &from,
                 const Vec3 &branch, const Vec3 &f, double zc) {
  const double len =
      std::sqrt(branch[0] * branch[0] + branch[1] * branch[1] + branch[2] * branch[2]);
  if (len <= 0) {
    return;
  }
  NetworkContact c;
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
}

} // namespace

std::vector<NetworkContact> frame_contacts(const AtomFrame &atoms, const ContactFrame *contacts,
                                           const ContactFrame *walls, const FlowSet &flow,
                                           double z0) {
  const Box &box = atoms.header.box;
  const IdIndex index(atoms.id);
  std::vector<NetworkContact> cs;
  if (contacts != nullptr) {
    for (std::size_t c = 0; c < contacts->size(); ++c) {
      const long i = index.find(contacts->id_i[c]), j = index.find(contacts->id_j[c]);
      if (i < 0 || j < 0) {
        continue;
      }
      const long si = flow.slot[static_cast<std::size_t>(i)];
      const long sj = flow.slot[static_cast<std::size_t>(j)];
      if (si < 0 && sj < 0) {
        continue;
      }
      const Vec3 &pi = contacts->pos_i[c], &pj = contacts->pos_j[c];
      const Vec3 b = min_image(pi, pj, box);
      const double zc = contacts->has_contact_point ? contacts->contact_point[c][2] - z0
                                                    : 0.5 * (pi[2] + pj[2]) - z0;
      if (si >= 0 && sj >= 0) {
        add_contact(cs, si, sj, pi, b, contacts->force[c], zc);
      } else if (si >= 0) {
        add_contact(cs, si, -1, pi, b, contacts->force[c], zc);
      } else {
        add_contact(cs, sj, -1, pj, Vec3{-b[0], -b[1], -b[2]}, contacts->force[c], zc);
      }
    }
  }
  if (walls != nullptr) {
    for (std::size_t c = 0; c < walls->size(); ++c) {
      const long i = index.find(walls->id_i[c]);
      if (i >= 0 && flow.slot[static_cast<std::size_t>(i)] >= 0) {
        add_contact(cs, flow.slot[static_cast<std::size_t>(i)], -1, walls->pos_i[c],
                    min_image(walls->pos_i[c], walls->contact_point[c], box), walls->force[c],
                    walls->contact_point[c][2] - z0);
      }
    }
  }
  return cs;
}

} // namespace chutepost
