#include "out/vtk_writer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLRectilinearGridWriter.h>

#include "cg/frame_geometry.hpp"
#include "io/errors.hpp"
#include "out/atomic_file.hpp"

namespace chutepost {
namespace {

// VTK writers write to a file name: write a temporary one, then rename it into place.
template <class Writer, class Data> void write_atomically(const std::string &path, Data *data) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  vtkNew<Writer> w;
  w->SetFileName(tmp.c_str());
  w->SetInputData(data);
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  if (w->Write() != 1) {
    std::remove(tmp.c_str());
    throw IoError(path + ": VTK writer failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw IoError(path + ": cannot rename " + tmp);
  }
}

vtkNew<vtkDoubleArray> array(const char *name, int components) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  return a;
}

} // namespace

void write_particles_vtp(const std::string &path, const AtomFrame &f,
                         const std::vector<int> &contacts) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  auto radius = array("radius", 1);
  auto velocity = array("velocity", 3);
  vtkNew<vtkIntArray> type, id, ncontacts;
  type->SetName("type");
  id->SetName("id");
  ncontacts->SetName("contacts");
  vtkNew<vtkCellArray> verts;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const vtkIdType p = points->InsertNextPoint(f.x[i], f.y[i], f.z[i]);
    verts->InsertNextCell(1, &p);
    radius->InsertNextValue(f.radius[i]);
    velocity->InsertNextTuple3(f.vx[i], f.vy[i], f.vz[i]);
    type->InsertNextValue(f.type[i]);
    id->InsertNextValue(static_cast<int>(f.id[i]));
    ncontacts->InsertNextValue(i < contacts.size() ? contacts[i] : 0);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  poly->GetPointData()->AddArray(radius);
  poly->GetPointData()->AddArray(velocity);
  poly->GetPointData()->AddArray(type);
  poly->GetPointData()->AddArray(id);
  poly->GetPointData()->AddArray(ncontacts);
  write_atomically<vtkXMLPolyDataWriter>(path, poly.GetPointer());
}

NetworkLines network_lines(const AtomFrame &atoms, const ContactFrame &contacts,
                           std::vector<int> *count) {
  NetworkLines out;
  const IdIndex index(atoms.id);
  const Box &box = atoms.header.box;
  if (count != nullptr) {
    count->assign(atoms.size(), 0);
  }
  auto inside = [&](const Vec3 &p) {
    for (int d = 0; d < 3; ++d) {
      if (box.periodic[d] && (p[d] < box.lo[d] || p[d] >= box.hi[d])) {
        return false;
      }
    }
    return true;
  };
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const Vec3 &pi = contacts.pos_i[c];
    const Vec3 pj = contacts.is_wall ? contacts.contact_point[c] : contacts.pos_j[c];
    const Vec3 b = min_image(pi, pj, box); // i - j
    const auto &f = contacts.force[c];
    const double len = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    const double fn = len > 0 ? std::fabs(f[0] * b[0] + f[1] * b[1] + f[2] * b[2]) / len : 0.0;
    const double ft = std::sqrt(std::max(0.0, f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - fn * fn));
    const Vec3 j_seen_from_i{pi[0] - b[0], pi[1] - b[1], pi[2] - b[2]};
    if (inside(j_seen_from_i)) { // one line inside the box
      out.a.push_back(pi);
      out.b.push_back(j_seen_from_i);
      out.fn.push_back(fn);
      out.ft.push_back(ft);
    } else { // across a periodic boundary: a half-line from each centre
      out.a.push_back(pi);
      out.b.push_back({pi[0] - 0.5 * b[0], pi[1] - 0.5 * b[1], pi[2] - 0.5 * b[2]});
      out.a.push_back(pj);
      out.b.push_back({pj[0] + 0.5 * b[0], pj[1] + 0.5 * b[1], pj[2] + 0.5 * b[2]});
      out.fn.insert(out.fn.end(), 2, fn);
      out.ft.insert(out.ft.end(), 2, ft);
    }
    if (count != nullptr) {
      for (const auto id : {contacts.id_i[c], contacts.id_j[c]}) {
        const long k = id >= 0 ? index.find(id) : -1;
        if (k >= 0) {
          ++(*count)[static_cast<std::size_t>(k)];
        }
      }
    }
  }
  return out;
}

void write_network_vtp(const std::string &path, const NetworkLines &lines) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  auto fn = array("force_normal", 1);
  auto ft = array("force_tangential", 1);
  for (std::size_t k = 0; k < lines.a.size(); ++k) {
    const vtkIdType ids[2] = {points->InsertNextPoint(lines.a[k].data()),
                              points->InsertNextPoint(lines.b[k].data())};
    cells->InsertNextCell(2, ids);
    fn->InsertNextValue(lines.fn[k]);
    ft->InsertNextValue(lines.ft[k]);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(cells);
  poly->GetCellData()->AddArray(fn);
  poly->GetCellData()->AddArray(ft);
  write_atomically<vtkXMLPolyDataWriter>(path, poly.GetPointer());
}

void write_profiles_vtr(const std::string &path, const ProfileTable &t, int phase) {
  vtkNew<vtkRectilinearGrid> grid;
  const auto n = static_cast<int>(t.nbins());
  grid->SetDimensions(1, 1, n);
  vtkNew<vtkDoubleArray> x, y, z;
  x->InsertNextValue(0.0);
  y->InsertNextValue(0.0);
  for (int k = 0; k < n; ++k) {
    z->InsertNextValue(t.at("z_mid", phase, static_cast<std::size_t>(k)));
  }
  grid->SetXCoordinates(x);
  grid->SetYCoordinates(y);
  grid->SetZCoordinates(z);
  for (const auto &name : t.columns()) {
    if (name == "phase_bin" || name == "phase") {
      continue;
    }
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    for (int k = 0; k < n; ++k) {
      a->InsertNextValue(t.at(name, phase, static_cast<std::size_t>(k)));
    }
    grid->GetPointData()->AddArray(a);
  }
  write_atomically<vtkXMLRectilinearGridWriter>(path, grid.GetPointer());
}

void write_pvd(const std::string &path,
               const std::vector<std::pair<double, std::string>> &entries) {
  AtomicFile f(path);
  auto &o = f.stream();
  o.precision(12);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto &[time, file] : entries) {
    o << "    <DataSet timestep=\"" << time << "\" file=\"" << file << "\"/>\n";
  }
  o << "  </Collection>\n</VTKFile>\n";
  f.commit();
}

} // namespace chutepost
