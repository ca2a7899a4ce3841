// VTK XML UnstructuredGrid writer for mechanisms (see vtk_writer.hpp).
#include "engine/io/vtk_writer.hpp"
#include <cstdlib>

#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "engine/base/format.hpp"
#include "engine/element/shape_functions.hpp"
#include "engine/io/output_file.hpp"
#include "engine/modal/modal.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/rigid_body.hpp"

namespace ancf {
namespace {

// Section corners (eta, zeta) in VTK hexahedron order within a slice.
constexpr double kCorners[4][2] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
// A box's corners in body coordinates (times half its sides), VTK hexahedron order.
constexpr double kBoxCorners[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                      {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
constexpr int kVtkHexahedron = 12;

// A point as a linear combination of nodal vectors: sum_k w_k x[dof_k .. dof_k + 2] (a beam's
// section corner: its 8 shape functions on two nodes; a rigid body's box corner: r + X_k c_k).
struct PointMap {
  std::array<int, 8> dof{};
  std::array<double, 8> w{};
  int count = 0;
  Vec3 At(const Eigen::VectorXd& x) const {
    Vec3 p = Vec3::Zero();
    for (int k = 0; k < count; ++k)
      p += w[static_cast<std::size_t>(k)] * x.segment<3>(dof[static_cast<std::size_t>(k)]);
    return p;
  }
};

struct Cell {
  std::array<std::size_t, 8> points;
  int body;     // beams 0.., then rigid bodies
  int element;  // global element index, -1 for a rigid body
  double xi;    // the centre's axial coordinate in its element
};

// Points shared between neighbouring slices and elements of a body (the end slice of element e
// is the start slice of e + 1; a ring's last is its first), and the cells.
struct Layout {
  std::vector<PointMap> points;
  std::vector<Cell> cells;
};

Layout MakeLayout(const Model& model) {
  Layout layout;
  const auto slice = [&](const ModelElement& e, double xi) {
    const BeamElement& el = e.element;
    const std::size_t first = layout.points.size();
    for (const auto& c : kCorners) {
      const ShapeAt shape = EvalShape(el.taper(), el.length(), el.section(), xi, c[0], c[1]);
      PointMap p;
      p.count = kShapeFunctions;
      for (int k = 0; k < kShapeFunctions; ++k) {
        p.dof[static_cast<std::size_t>(k)] = NodeDof(e.nodes[static_cast<std::size_t>(k / 4)], 3 * (k % 4));
        p.w[static_cast<std::size_t>(k)] = shape.s(k);
      }
      layout.points.push_back(p);
    }
    return first;
  };
  for (std::size_t b = 0; b < model.bodies().size(); ++b) {
    const Body& body = model.bodies()[b];
    std::size_t previous = 0, body_start = 0;
    for (std::size_t k = 0; k < body.elements.size(); ++k) {
      const int el = body.elements[k];
      const ModelElement& e = model.elements()[static_cast<std::size_t>(el)];
      if (k == 0) previous = body_start = slice(e, 0.0);
      for (int s = 1; s <= kVtkSlicesPerElement; ++s) {
        const bool closes = body.closed && k + 1 == body.elements.size() && s == kVtkSlicesPerElement;
        const std::size_t next = closes ? body_start : slice(e, static_cast<double>(s) / kVtkSlicesPerElement);
        Cell cell{{}, static_cast<int>(b), el, (s - 0.5) / kVtkSlicesPerElement};
        for (std::size_t c = 0; c < 4; ++c) {
          cell.points[c] = previous + c;
          cell.points[c + 4] = next + c;
        }
        layout.cells.push_back(cell);
        previous = next;
      }
    }
  }
  for (std::size_t b = 0; b < model.rigid_bodies().size(); ++b) {
    const RigidBody& body = model.rigid_bodies()[b];
    const Vec3 half = 0.5 * RigidBodyBox(body.spec);
    Cell cell{{}, static_cast<int>(model.bodies().size() + b), -1, 0.0};
    for (std::size_t c = 0; c < 8; ++c) {
      PointMap p;
      p.count = 4;
      p.dof[0] = NodeDof(body.node, kPosition);
      p.w[0] = 1.0;
      for (int k = 0; k < 3; ++k) {
        p.dof[static_cast<std::size_t>(k + 1)] = NodeDof(body.node, 3 * (k + 1));
        p.w[static_cast<std::size_t>(k + 1)] = body.spec.visual_center(k) + kBoxCorners[c][k] * half(k);
      }
      cell.points[c] = layout.points.size();
      layout.points.push_back(p);
    }
    layout.cells.push_back(cell);
  }
  return layout;
}

Vec24 Gather(const Eigen::VectorXd& x, const ModelElement& e) {
  Vec24 local;
  local.head<12>() = x.segment<12>(NodeDof(e.nodes[0], 0));
  local.tail<12>() = x.segment<12>(NodeDof(e.nodes[1], 0));
  return local;
}

double VonMises(const Mat3& S) {
  const double a = S(0, 0) - S(1, 1), b = S(1, 1) - S(2, 2), c = S(2, 2) - S(0, 0);
  return std::sqrt(0.5 * (a * a + b * b + c * c) + 3.0 * (S(0, 1) * S(0, 1) + S(1, 2) * S(1, 2) + S(0, 2) * S(0, 2)));
}

void WriteVectors(std::ostream& out, const char* name, const Layout& layout, const Eigen::VectorXd& x) {
  out << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < layout.points.size(); ++k) {
    const Vec3 p = layout.points[k].At(x);
    if (!p.allFinite()) {
      throw OutputError("--vtk: " + std::string(name) + " at point " + std::to_string(k) + " = " + FormatVector(p) +
                        ": not finite; nothing non-finite is written");
    }
    out << "          " << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  out << "        </DataArray>\n";
}

template <class F>
void WriteCellArray(std::ostream& out, const char* type, const char* name, const Layout& layout, F value) {
  out << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < layout.cells.size(); ++k) {
    const auto v = value(layout.cells[k]);
    if (!std::isfinite(static_cast<double>(v))) {
      throw OutputError("--vtk: " + std::string(name) + " of cell " + std::to_string(k) + " = " +
                        FormatNumber(static_cast<double>(v)) + ": not finite; nothing non-finite is written");
    }
    out << "          " << v << "\n";
  }
  out << "        </DataArray>\n";
}

// One .vtu: geometry at q, the displacement field, optional velocity; per cell the von Mises
// stress (beams; 0 on rigid bodies), body_id and element_id.
void WriteVtu(const Model& model, const Layout& layout, const std::filesystem::path& path, const Eigen::VectorXd& q,
              const Eigen::VectorXd& displacement, const Eigen::VectorXd* v, const std::string& field_data) {
  std::ostringstream out;
  out << std::setprecision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n"
      << field_data << "    <Piece NumberOfPoints=\"" << layout.points.size() << "\" NumberOfCells=\""
      << layout.cells.size() << "\">\n"
      << "      <PointData Vectors=\"displacement\">\n";
  WriteVectors(out, "displacement", layout, displacement);
  if (v) WriteVectors(out, "velocity", layout, *v);
  out << "      </PointData>\n      <CellData Scalars=\"von_mises\">\n";
  WriteCellArray(out, "Float64", "von_mises", layout, [&](const Cell& c) {
    if (c.element < 0) return 0.0;
    const ModelElement& e = model.elements()[static_cast<std::size_t>(c.element)];
    return VonMises(e.element.CalcStrainStress(Gather(q, e), c.xi, 0.0, 0.0).stress);
  });
  WriteCellArray(out, "Int32", "body_id", layout, [](const Cell& c) { return c.body; });
  WriteCellArray(out, "Int32", "element_id", layout, [](const Cell& c) { return c.element; });
  out << "      </CellData>\n      <Points>\n";
  WriteVectors(out, "points", layout, q);
  out << "      </Points>\n      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Cell& c : layout.cells) {
    out << "         ";
    for (std::size_t p : c.points) out << " " << p;
    out << "\n";
  }
  out << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 1; c <= layout.cells.size(); ++c) out << "          " << 8 * c << "\n";
  out << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < layout.cells.size(); ++c) out << "          " << kVtkHexahedron << "\n";
  out << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  // One whole file (a temporary renamed into place): an interrupted run never leaves a
  // truncated frame.
  WriteOutput(path.string(), out.str(), "--vtk");
}

// The executables check their VTK folder before any work; one that fails later (removed
// during the run) is an output failure.
void EnsureFolder(const std::filesystem::path& dir) {
  try {
    CheckOutputFolder(dir, "--vtk");
  } catch (const std::invalid_argument& e) {
    throw OutputError(e.what());
  }
}

}  // namespace

struct VtkSeries::Geometry {
  Layout layout;
};

VtkSeries::VtkSeries(const Model& model, const std::filesystem::path& dir, const std::string& name)
    : model_(model), dir_(dir), name_(name), geometry_(std::make_shared<Geometry>(Geometry{MakeLayout(model)})) {
  EnsureFolder(dir_);
}

void VtkSeries::Write(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const std::string file = name_ + "_" + std::to_string(times_.size()) + ".vtu";
  const std::string field =
      "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"time\" NumberOfTuples=\"1\" "
      "format=\"ascii\">" +
      FormatNumber(t) + "</DataArray>\n    </FieldData>\n";
  WriteVtu(model_, geometry_->layout, dir_ / file, q, q - model_.reference(), v.size() ? &v : nullptr, field);
  times_.push_back(t);
  WritePvd();
}

void VtkSeries::Continue(long frames) {
  const std::filesystem::path pvd = dir_ / (name_ + ".pvd");
  std::ifstream in(pvd, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string collection = text.str();
  times_.clear();
  const std::string key = "timestep=\"";
  for (std::size_t at = collection.find(key); at != std::string::npos && static_cast<long>(times_.size()) < frames;
       at = collection.find(key, at + 1)) {
    times_.push_back(std::strtod(collection.c_str() + at + key.size(), nullptr));
  }
  if (static_cast<long>(times_.size()) < frames) {
    throw std::invalid_argument("--vtk " + dir_.string() + ": " + pvd.filename().string() + " holds " +
                                std::to_string(times_.size()) + " frames, the run to continue wrote " +
                                std::to_string(frames));
  }
}

void VtkSeries::WritePvd() const {
  // One whole file: the collection is always complete.
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (std::size_t k = 0; k < times_.size(); ++k) {
    out << "    <DataSet timestep=\"" << FormatNumber(times_[k]) << "\" file=\"" << name_ << "_" << k << ".vtu\"/>\n";
  }
  out << "  </Collection>\n</VTKFile>\n";
  WriteOutput((dir_ / (name_ + ".pvd")).string(), out.str(), "--vtk");
}

void WriteModeShapes(const Model& model, const ModalResult& modes, const std::filesystem::path& dir,
                     const std::string& name) {
  EnsureFolder(dir);
  const Layout layout = MakeLayout(model);
  for (const Mode& m : modes.modes) {
    const std::string field =
        "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"frequency_hz\" NumberOfTuples=\"1\" "
        "format=\"ascii\">" +
        FormatNumber(m.frequency_hz) + "</DataArray>\n    </FieldData>\n";
    WriteVtu(model, layout, dir / (name + "_mode" + std::to_string(m.index) + ".vtu"), model.reference(), m.shape,
             nullptr, field);
  }
}

}  // namespace ancf
