#include "cg/network_contacts.hpp"

#include "cg/flow_contacts.hpp"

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
  std::vector<NetworkContact> cs;
  const auto slot = [&](long i) { return flow.slot[static_cast<std::size_t>(i)]; };
  for_each_flow_contact(
      IdIndex(atoms.id), contacts, walls, [&](long i) { return slot(i) >= 0; },
      [&](const FlowContact &fc) {
        const double zc = fc.contact_point != nullptr ? (*fc.contact_point)[2] - z0
                                                      : 0.5 * (fc.centre[2] + fc.other[2]) - z0;
        add_contact(cs, slot(fc.flow), fc.partner >= 0 ? slot(fc.partner) : -1, fc.centre,
                    min_image(fc.centre, fc.other, box), fc.force, zc);
      });
  return cs;
}

} // namespace chutepost
