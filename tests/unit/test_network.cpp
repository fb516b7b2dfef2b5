// Force-network statistics on constructed contact sets with known answers (SPEC.md 6).
#include <gtest/gtest.h>

#include "cg/frame_geometry.hpp"
#include "cg/network.hpp"

using namespace chutepost;

namespace {

struct Scene {
  AtomFrame atoms;
  ContactFrame contacts;
  void atom(double x, double y, double z, int type = 2) {
    atoms.id.push_back(static_cast<std::int64_t>(atoms.id.size() + 1));
    atoms.type.push_back(type);
    atoms.x.push_back(x);
    atoms.y.push_back(y);
    atoms.z.push_back(z);
    for (auto *v : {&atoms.vx, &atoms.vy, &atoms.vz, &atoms.fx, &atoms.fy, &atoms.fz}) {
      v->push_back(0.0);
    }
    atoms.radius.push_back(0.5);
    atoms.mass.push_back(1.0);
  }
  // contact between atoms a and b (1-based ids) with force f_n along b -> a on a
  void contact(std::size_t a, std::size_t b, double fn, double ft = 0.0) {
    const Vec3 pa{atoms.x[a - 1], atoms.y[a - 1], atoms.z[a - 1]},
        pb{atoms.x[b - 1], atoms.y[b - 1], atoms.z[b - 1]};
    Vec3 d{pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]};
    for (int k = 0; k < 2; ++k) { // periodic x, y
      const double L = atoms.header.box.length(k);
      d[k] -= L * std::round(d[k] / L);
    }
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    // a tangential part along a direction normal to d
    const Vec3 t = std::fabs(d[2]) < 0.9 * len ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
    contacts.id_i.push_back(static_cast<std::int64_t>(a));
    contacts.id_j.push_back(static_cast<std::int64_t>(b));
    contacts.pos_i.push_back(pa);
    contacts.pos_j.push_back(pb);
    contacts.force.push_back(
        {fn * d[0] / len + ft * t[0], fn * d[1] / len + ft * t[1], fn * d[2] / len + ft * t[2]});
  }
  Scene(double lx = 4, double ly = 4) {
    atoms.header.box.lo = {0, 0, -3};
    atoms.header.box.hi = {lx, ly, 40};
    atoms.header.box.periodic = {true, true, false};
  }
};

NetworkAccumulator accumulator() {
  NetworkSettings s;
  s.profile.bins = DepthBins{0.0, 1.0};
  s.profile.base_top = 0.0;
  s.profile.flow_types = {2};
  s.mu = 0.5;
  return NetworkAccumulator(s, PhaseClock::none(1e-4));
}

double value(const FrameNetwork &f, const std::string &name) {
  const auto &n = FrameNetwork::names();
  for (std::size_t k = 0; k < n.size(); ++k) {
    if (name == n[k]) {
      return f.values[k];
    }
  }
  throw std::out_of_range(name);
}

} // namespace

TEST(Network, CubicPackingIsIsotropicWithSixNeighbours) {
  // 4 x 4 x 4 simple cubic, periodic in x and y; the bottom layer touches base spheres
  Scene s;
  auto id = [](int i, int j, int k) { return static_cast<std::size_t>(1 + i + 4 * j + 16 * k); };
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        s.atom(0.5 + i, 0.5 + j, 0.5 + k);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      s.atom(0.5 + i, 0.5 + j, -0.5, 1); // base spheres
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) {
        s.contact(id(i, j, k), id((i + 1) % 4, j, k), 1.0);
        s.contact(id(i, j, k), id(i, (j + 1) % 4, k), 1.0);
        if (k < 3) {
          s.contact(id(i, j, k + 1), id(i, j, k), 1.0);
        }
      }
    }
  }
  // 16 more vertical contacts with the base: 64 contacts along each axis
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      s.contact(id(i, j, 0), static_cast<std::size_t>(65 + i + 4 * j), 1.0);
    }
  }
  NetworkAccumulator acc = accumulator();
  const FrameNetwork f = acc.analyse(s.atoms, &s.contacts, nullptr);
  EXPECT_NEAR(value(f, "fabric_xx"), 1.0 / 3, 1e-12);
  EXPECT_NEAR(value(f, "fabric_yy"), 1.0 / 3, 1e-12);
  EXPECT_NEAR(value(f, "fabric_zz"), 1.0 / 3, 1e-12);
  EXPECT_NEAR(value(f, "anisotropy"), 0.0, 1e-12);
  EXPECT_NEAR(value(f, "coordination"), (2 * (64 + 64 + 48) + 16) / 64.0, 1e-12);
  EXPECT_EQ(value(f, "rattler_fraction"), 0.0);
  EXPECT_EQ(value(f, "binary_fraction"), 0.0);
  EXPECT_EQ(value(f, "largest_cluster"), 1.0);
  EXPECT_EQ(value(f, "cluster_spans"), 1.0);
  // interior layers: six contacts per particle
  const auto &rows = acc.depth()[0];
  ASSERT_GE(rows.size(), 3u);
  EXPECT_NEAR(rows[1].particle_contacts / rows[1].particles, 6.0, 1e-12);
  EXPECT_NEAR(rows[2].particle_contacts / rows[2].particles, 6.0, 1e-12);
}

TEST(Network, IsolatedPairIsABinaryCollision) {
  Scene s(10, 10);
  s.atom(2.0, 2.0, 5.0);
  s.atom(2.9, 2.0, 5.3);
  s.atom(7.0, 7.0, 1.0); // a rattler
  s.contact(1, 2, 3.0);
  NetworkAccumulator acc = accumulator();
  const FrameNetwork f = acc.analyse(s.atoms, &s.contacts, nullptr);
  EXPECT_EQ(value(f, "binary_fraction"), 1.0);
  EXPECT_NEAR(value(f, "one_contact_fraction"), 2.0 / 3, 1e-15);
  EXPECT_NEAR(value(f, "rattler_fraction"), 1.0 / 3, 1e-15);
  EXPECT_NEAR(value(f, "mean_fn"), 3.0, 1e-12);
}

// The picture's frame is the one whose total normal force is nearest the phase's mean,
// neither the last one nor the median: frames with f_n 3, 0.5, 1, 2, 14 (mean 4.1,
// median 2) give the first.
TEST(Network, PictureFrameIsTheRepresentativeNotTheLast) {
  NetworkAccumulator acc = accumulator();
  std::vector<Scene> frames;
  for (const double fn : {3.0, 0.5, 1.0, 2.0, 14.0}) {
    Scene s(10, 10);
    s.atoms.header.step = 100 * static_cast<std::int64_t>(frames.size() + 1);
    s.atom(2.0, 2.0, 5.0);
    s.atom(2.9, 2.0, 5.3);
    s.contact(1, 2, fn);
    acc.add(s.atoms, &s.contacts, nullptr);
    frames.push_back(s);
  }
  ASSERT_EQ(acc.representative_steps(), std::vector<std::int64_t>{100});
  acc.keep_picture(frames[0].atoms, &frames[0].contacts, nullptr);
  const auto &pic = acc.pictures()[0];
  EXPECT_EQ(pic.step, 100);
  ASSERT_EQ(pic.contacts.size(), 1U);
  EXPECT_NEAR(pic.contacts[0].fn, 3.0, 1e-12);
}

TEST(Network, ChainFromBaseToSurfaceSpansAndABrokenOneDoesNot) {
  Scene s(10, 10);
  s.atom(5, 5, -0.5, 1); // base sphere, id 1
  for (int k = 0; k < 6; ++k) {
    s.atom(5, 5, 0.5 + k); // ids 2..7
  }
  s.contact(2, 1, 1.0);
  for (std::size_t k = 2; k < 7; ++k) {
    s.contact(k + 1, k, 1.0);
  }
  NetworkAccumulator acc = accumulator();
  const FrameNetwork whole = acc.analyse(s.atoms, &s.contacts, nullptr);
  EXPECT_EQ(value(whole, "cluster_spans"), 1.0);
  EXPECT_EQ(value(whole, "largest_cluster"), 1.0);
  // break the chain in the middle: no cluster reaches from the base to the top
  Scene b = s;
  b.contacts.id_i.erase(b.contacts.id_i.begin() + 3);
  b.contacts.id_j.erase(b.contacts.id_j.begin() + 3);
  b.contacts.pos_i.erase(b.contacts.pos_i.begin() + 3);
  b.contacts.pos_j.erase(b.contacts.pos_j.begin() + 3);
  b.contacts.force.erase(b.contacts.force.begin() + 3);
  const FrameNetwork broken = acc.analyse(b.atoms, &b.contacts, nullptr);
  EXPECT_EQ(value(broken, "cluster_spans"), 0.0);
  EXPECT_NEAR(value(broken, "largest_cluster"), 3.0 / 6, 1e-15);
}

TEST(Network, UniaxialContactsHaveFullAnisotropyAndSlidingIsDetected) {
  Scene s(10, 10);
  for (int k = 0; k < 4; ++k) {
    s.atom(3, 3, 1 + k);
  }
  s.contact(2, 1, 2.0, 1.0);   // |f_t| = mu f_n: sliding
  s.contact(3, 2, 2.0, 0.5);   // not sliding
  s.contact(4, 3, 2.0, 0.999); // within 0.1 % of mu f_n: sliding
  NetworkAccumulator acc = accumulator();
  const FrameNetwork f = acc.analyse(s.atoms, &s.contacts, nullptr);
  EXPECT_NEAR(value(f, "fabric_zz"), 1.0, 1e-12);
  EXPECT_NEAR(value(f, "anisotropy"), 1.0, 1e-12);
  EXPECT_NEAR(value(f, "anisotropy_force"), 1.0, 1e-12);
  EXPECT_NEAR(value(f, "sliding_fraction"), 2.0 / 3, 1e-12);
  EXPECT_NEAR(value(f, "strong_fraction"), 0.0, 1e-12); // all equal: none above the mean
}
