// VTK output read back with VTK's own readers holds the same points, lines and arrays.
#include <gtest/gtest.h>

#include <fstream>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLRectilinearGridReader.h>

#include "out/vtk_writer.hpp"
#include "synthetic.hpp"

using namespace chutepost;

namespace {

AtomFrame three_atoms() {
  AtomFrame f = test::random_frame(7, 0, 1); // six base atoms
  f.x[0] = 0.2;                              // atom 1 and atom 2 touch across x = 0
  f.x[1] = 5.75;                             // (box 6 wide)
  f.y[0] = f.y[1] = 1.0;
  f.z[0] = f.z[1] = 3.5;
  f.x[2] = 3.0;
  f.y[2] = 1.0;
  f.z[2] = 3.5;
  f.x[3] = 3.0; // atom 4 right below atom 3
  f.y[3] = 1.0;
  f.z[3] = 2.5;
  return f;
}

ContactFrame two_contacts(const AtomFrame &f) {
  ContactFrame c;
  c.id_i = {1, 3};
  c.id_j = {2, 4};
  c.pos_i = {{f.x[0], f.y[0], f.z[0]}, {f.x[2], f.y[2], f.z[2]}};
  c.pos_j = {{f.x[1], f.y[1], f.z[1]}, {f.x[3], f.y[3], f.z[3]}};
  c.force = {{3.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};
  return c;
}

} // namespace

TEST(Vtk, ParticlesReadBack) {
  test::TempDir dir;
  const AtomFrame f = test::random_frame(3, 20, 5);
  std::vector<int> count(f.size());
  for (std::size_t i = 0; i < count.size(); ++i) {
    count[i] = static_cast<int>(i % 4);
  }
  write_particles_vtp(dir.file("p.vtp"), f, count);
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(dir.file("p.vtp").c_str());
  r->Update();
  vtkPolyData *poly = r->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), static_cast<vtkIdType>(f.size()));
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    EXPECT_EQ(p[0], f.x[static_cast<std::size_t>(i)]);
    EXPECT_EQ(p[2], f.z[static_cast<std::size_t>(i)]);
  }
  vtkDataArray *v = poly->GetPointData()->GetArray("velocity");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->GetNumberOfComponents(), 3);
  EXPECT_EQ(v->GetTuple3(5)[0], f.vx[5]);
  ASSERT_NE(poly->GetPointData()->GetArray("radius"), nullptr);
  ASSERT_NE(poly->GetPointData()->GetArray("type"), nullptr);
  EXPECT_EQ(poly->GetPointData()->GetArray("contacts")->GetTuple1(7), 3.0);
}

TEST(Vtk, NetworkLinesStayInsideTheBox) {
  test::TempDir dir;
  const AtomFrame f = three_atoms();
  const ContactFrame c = two_contacts(f);
  std::vector<int> count;
  const NetworkLines lines = network_lines(f, c, &count);
  // the periodic contact becomes two half-lines, the other one line
  ASSERT_EQ(lines.a.size(), 3u);
  for (std::size_t k = 0; k < lines.a.size(); ++k) {
    for (const auto &p : {lines.a[k], lines.b[k]}) {
      EXPECT_GE(p[0], -0.5);
      EXPECT_LE(p[0], 6.5);
    }
    const double dx = lines.b[k][0] - lines.a[k][0];
    EXPECT_LT(std::fabs(dx), 1.0); // never a box-spanning line
  }
  EXPECT_NEAR(lines.fn[0], 3.0, 1e-12);
  EXPECT_EQ(count[0], 1);
  EXPECT_EQ(count[1], 1);
  write_network_vtp(dir.file("n.vtp"), lines);
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(dir.file("n.vtp").c_str());
  r->Update();
  vtkPolyData *poly = r->GetOutput();
  EXPECT_EQ(poly->GetNumberOfLines(), 3);
  vtkDataArray *fn = poly->GetCellData()->GetArray("force_normal");
  ASSERT_NE(fn, nullptr);
  EXPECT_NEAR(fn->GetTuple1(2), 1.0, 1e-12);
  ASSERT_NE(poly->GetCellData()->GetArray("force_tangential"), nullptr);
}

TEST(Vtk, ProfilesGridHasOneArrayPerColumn) {
  test::TempDir dir;
  {
    std::ofstream o(dir.file("profiles.csv"));
    o << "phase_bin,phase,z_lo,z_mid,z_hi,phi,s_zz\n";
    for (int p = 0; p < 2; ++p) {
      for (int k = 0; k < 3; ++k) {
        o << p << ',' << p * 0.5 << ',' << k << ',' << k + 0.5 << ',' << k + 1 << ','
          << 0.5 + 0.01 * k << ',' << 10 * p + k << '\n';
      }
    }
  }
  const ProfileTable t(dir.file("profiles.csv"));
  write_profiles_vtr(dir.file("p1.vtr"), t, 1);
  vtkNew<vtkXMLRectilinearGridReader> r;
  r->SetFileName(dir.file("p1.vtr").c_str());
  r->Update();
  vtkRectilinearGrid *g = r->GetOutput();
  EXPECT_EQ(g->GetNumberOfPoints(), 3);
  ASSERT_NE(g->GetPointData()->GetArray("s_zz"), nullptr);
  EXPECT_EQ(g->GetPointData()->GetArray("s_zz")->GetTuple1(2), 12.0);
  EXPECT_EQ(g->GetPointData()->GetNumberOfArrays(), 5); // z_lo z_mid z_hi phi s_zz
}
