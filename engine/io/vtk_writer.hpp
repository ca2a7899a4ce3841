// ParaView output (VTK XML) of a whole mechanism, one dataset per frame: each beam as its
// deformed volume, hexahedra between slices of each element whose points the neighbouring
// slices and elements of the body share (a slice at xi carries the four section corners
// r(xi, +-1/2, +-1/2) = S e, docs/theory.md §2.2); each rigid body as a box moving with its frame
// (its visual box, or the box of its mass and second moments). Point data: displacement [m]
// (and velocity [m/s] when given); cell data: von Mises stress of the second Piola-Kirchhoff
// stress at the cell centre on the axis [Pa] (0 on rigid bodies), body_id (beams in model order,
// then rigid bodies) and element_id (-1 on rigid bodies). A time series is one .vtu per output
// time plus a .pvd collection, rewritten after every frame so that an interrupted run leaves
// valid files. Modal results: one .vtu per mode with the mode shape as the displacement field and
// the frequency as field data.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/model/model.hpp"

namespace ancf {

struct ModalResult;

// Hexahedra along each element (>= 1).
inline constexpr int kVtkSlicesPerElement = 4;

class VtkSeries {
 public:
  // Creates dir if needed; files are dir/<name>_<k>.vtu and dir/<name>.pvd. Throws
  // std::invalid_argument naming the folder when it cannot be created or written.
  VtkSeries(const Model& model, const std::filesystem::path& dir, const std::string& name);

  // Writes the frame at time t [s] for coordinates q and (when non-empty) velocities v.
  void Write(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  // Continues the series of a run being resumed: its first `frames` frames (their times read
  // from the .pvd) stay and the next Write is frame `frames`. Throws std::invalid_argument when
  // the collection holds fewer.
  void Continue(long frames);

 private:
  void WritePvd() const;
  struct Geometry;  // the points as combinations of nodal vectors, the cells

  const Model& model_;
  std::filesystem::path dir_;
  std::string name_;
  std::shared_ptr<const Geometry> geometry_;
  std::vector<double> times_;
};

// Writes dir/<name>_mode<k>.vtu for each mode: the reference geometry with the unit-modal-mass
// shape as displacement, and FieldData frequency_hz. Throws as VtkSeries.
void WriteModeShapes(const Model& model, const ModalResult& modes, const std::filesystem::path& dir,
                     const std::string& name);

}  // namespace ancf
