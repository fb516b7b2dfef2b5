// The contacts of one frame that touch a flow particle, each seen from that particle:
// the one walk over a frame's contact dumps, shared by the profiles' contact stress
// (cg/profile_sums.cpp) and the force network (cg/network_contacts.cpp), so that both
// pair the dumped ids with atoms, orient base contacts and treat walls the same way.
#pragma once

#include <cstddef>

#include "cg/frame_geometry.hpp"
#include "io/frames.hpp"

namespace chutepost {

struct FlowContact {
  long flow = -1;    // atom index of the flow particle the contact is seen from
  long partner = -1; // atom index of the other flow particle; -1: base sphere or wall
  long base = -1;    // atom index of the base sphere of a flow-base contact; else -1
  Vec3 centre{};     // centre of `flow` as the contact dump wrote it
  Vec3 other{};      // centre of the other sphere, or the wall's contact point
  Vec3 force{};      // force on `flow`
  const Vec3 *contact_point = nullptr; // as dumped; nullptr when the dump has none
};

// Calls visit(const FlowContact &) for every particle-particle contact with at least one
// flow particle (seen from particle i when both are; from the flow particle, with the
// force turned onto it, when the other is a base sphere) and for every wall contact of a
// flow particle. is_flow(atom index) says which atoms are flow particles. Returns the
// number of contacts whose ids are not atoms of the frame (index: the frame's atom ids;
// such contacts are left out).
template <class IsFlow, class Visit>
std::size_t for_each_flow_contact(const IdIndex &index, const ContactFrame *contacts,
                                  const ContactFrame *walls, IsFlow is_flow, Visit visit) {
  std::size_t unmatched = 0;
  if (contacts != nullptr) {
    for (std::size_t c = 0; c < contacts->size(); ++c) {
      const long i = index.find(contacts->id_i[c]), j = index.find(contacts->id_j[c]);
      if (i < 0 || j < 0) {
        ++unmatched;
        continue;
      }
      const bool fi = is_flow(i), fj = is_flow(j);
      if (!fi && !fj) {
        continue;
      }
      FlowContact fc;
      fc.contact_point = contacts->has_contact_point ? &contacts->contact_point[c] : nullptr;
      const Vec3 &f = contacts->force[c]; // the force on i
      if (fi) {
        fc.flow = i;
        fc.centre = contacts->pos_i[c];
        fc.other = contacts->pos_j[c];
        fc.force = f;
      } else {
        fc.flow = j;
        fc.centre = contacts->pos_j[c];
        fc.other = contacts->pos_i[c];
        fc.force = Vec3{-f[0], -f[1], -f[2]};
      }
      if (fi && fj) {
        fc.partner = j;
      } else {
        fc.base = fi ? j : i;
      }
      visit(fc);
    }
  }
  if (walls != nullptr) {
    for (std::size_t c = 0; c < walls->size(); ++c) {
      const long i = index.find(walls->id_i[c]);
      if (i < 0) {
        ++unmatched;
        continue;
      }
      if (!is_flow(i)) {
        continue;
      }
      FlowContact fc;
      fc.flow = i;
      fc.centre = walls->pos_i[c];
      fc.other = walls->contact_point[c];
      fc.force = walls->force[c];
      fc.contact_point = &walls->contact_point[c];
      visit(fc);
    }
  }
  return unmatched;
}

} // namespace chutepost
