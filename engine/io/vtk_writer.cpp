// VTK XML UnstructuredGrid writer for beams (see vtk_writer.hpp).
#include "engine/io/vtk_writer.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "engine/base/format.hpp"
#include "engine/element/shape_functions.hpp"
#include "engine/modal/modal.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// Section corners (eta, zeta) in VTK hexahedron order within a slice.
constexpr double kCorners[4][2] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};

Vec24 Gather(const Eigen::VectorXd& x, const ModelElement& e) {
  Vec24 local;
  local.head<12>() = x.segment<12>(NodeDof(e.nodes[0], 0));
  local.tail<12>() = x.segment<12>(NodeDof(e.nodes[1], 0));
  return local;
}

// Point field sampled like the geometry: sum_k s_k(xi, eta, zeta) x_k for element coordinates x.
void AppendSamples(const ModelElement& e, const Vec24& x, std::vector<Vec3>& out) {
  const BeamElement& el = e.element;
  for (int s = 0; s <= kVtkSlicesPerElement; ++s) {
    const double xi = static_cast<double>(s) / kVtkSlicesPerElement;
    for (const auto& c : kCorners) {
      const ShapeAt shape = EvalShape(el.taper(), el.length(), el.section(), xi, c[0], c[1]);
      out.push_back(AsNodalVectors(x) * shape.s);
    }
  }
}

double VonMises(const Mat3& S) {
  const double a = S(0, 0) - S(1, 1), b = S(1, 1) - S(2, 2), c = S(2, 2) - S(0, 0);
  return std::sqrt(0.5 * (a * a + b * b + c * c) + 3.0 * (S(0, 1) * S(0, 1) + S(1, 2) * S(1, 2) + S(0, 2) * S(0, 2)));
}

void WriteVectors(std::ostream& out, const char* name, const std::vector<Vec3>& v) {
  out << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& p : v) out << "          " << p.x() << " " << p.y() << " " << p.z() << "\n";
  out << "        </DataArray>\n";
}

// One .vtu: geometry at q, displacement q - q0 sampled, optional velocity, von Mises per cell.
void WriteVtu(const Model& model, const std::filesystem::path& path, const Eigen::VectorXd& q,
              const Eigen::VectorXd& displacement, const Eigen::VectorXd* v, const std::string& field_data) {
  std::vector<Vec3> points, disp, vel;
  std::vector<double> mises;
  for (const ModelElement& e : model.elements()) {
    const Vec24 qe = Gather(q, e);
    AppendSamples(e, qe, points);
    AppendSamples(e, Gather(displacement, e), disp);
    if (v) AppendSamples(e, Gather(*v, e), vel);
    for (int s = 0; s < kVtkSlicesPerElement; ++s) {
      const double xi = (s + 0.5) / kVtkSlicesPerElement;
      mises.push_back(VonMises(e.element.CalcStrainStress(qe, xi, 0.0, 0.0).stress));
    }
  }
  const std::size_t cells = mises.size();
  std::ostringstream out;
  out << std::setprecision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n"
      << field_data << "    <Piece NumberOfPoints=\"" << points.size() << "\" NumberOfCells=\"" << cells << "\">\n"
      << "      <PointData Vectors=\"displacement\">\n";
  WriteVectors(out, "displacement", disp);
  if (v) WriteVectors(out, "velocity", vel);
  out << "      </PointData>\n      <CellData Scalars=\"von_mises\">\n"
      << "        <DataArray type=\"Float64\" Name=\"von_mises\" format=\"ascii\">\n";
  for (double m : mises) out << "          " << m << "\n";
  out << "        </DataArray>\n      </CellData>\n      <Points>\n";
  WriteVectors(out, "points", points);
  out << "      </Points>\n      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  // Each element's slices s and s+1 bound hexahedron s (4 corners of each slice).
  std::size_t base = 0;
  for (std::size_t el = 0; el < model.elements().size(); ++el) {
    for (int s = 0; s < kVtkSlicesPerElement; ++s) {
      const std::size_t a = base + 4 * s, b = a + 4;
      out << "          " << a << " " << a + 1 << " " << a + 2 << " " << a + 3 << " " << b << " " << b + 1 << " "
          << b + 2 << " " << b + 3 << "\n";
    }
    base += 4 * (kVtkSlicesPerElement + 1);
  }
  out << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 1; c <= cells; ++c) out << "          " << 8 * c << "\n";
  out << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c) out << "          12\n";
  out << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  // Written to a temporary and renamed: an interrupted run never leaves a truncated frame.
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream file(tmp);
    file << out.str();
    file.flush();
    if (!file) throw std::invalid_argument("--vtk: cannot write " + path.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::invalid_argument("--vtk: cannot rename " + tmp.string() + ": " + ec.message());
}

void EnsureFolder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::invalid_argument("--vtk " + dir.string() + ": cannot create the folder (" + ec.message() + ")");
  }
}

}  // namespace

VtkSeries::VtkSeries(const Model& model, const std::filesystem::path& dir, const std::string& name)
    : model_(model), dir_(dir), name_(name) {
  EnsureFolder(dir_);
}

void VtkSeries::Write(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const std::string file = name_ + "_" + std::to_string(times_.size()) + ".vtu";
  const std::string field =
      "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"time\" NumberOfTuples=\"1\" "
      "format=\"ascii\">" +
      FormatNumber(t) + "</DataArray>\n    </FieldData>\n";
  WriteVtu(model_, dir_ / file, q, q - model_.reference(), v.size() ? &v : nullptr, field);
  times_.push_back(t);
  WritePvd();
}

void VtkSeries::WritePvd() const {
  // Written to a temporary and renamed: the collection is always complete.
  const std::filesystem::path path = dir_ / (name_ + ".pvd"), tmp = dir_ / (name_ + ".pvd.tmp");
  {
    std::ofstream out(tmp);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (std::size_t k = 0; k < times_.size(); ++k) {
      out << "    <DataSet timestep=\"" << FormatNumber(times_[k]) << "\" file=\"" << name_ << "_" << k << ".vtu\"/>\n";
    }
    out << "  </Collection>\n</VTKFile>\n";
    out.flush();
    if (!out) throw std::invalid_argument("--vtk: cannot write " + path.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::invalid_argument("--vtk: cannot rename " + tmp.string() + ": " + ec.message());
}

void WriteModeShapes(const Model& model, const ModalResult& modes, const std::filesystem::path& dir,
                     const std::string& name) {
  EnsureFolder(dir);
  for (const Mode& m : modes.modes) {
    const std::string field =
        "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"frequency_hz\" NumberOfTuples=\"1\" "
        "format=\"ascii\">" +
        FormatNumber(m.frequency_hz) + "</DataArray>\n    </FieldData>\n";
    WriteVtu(model, dir / (name + "_mode" + std::to_string(m.index) + ".vtu"), model.reference(), m.shape, nullptr,
             field);
  }
}

}  // namespace ancf
