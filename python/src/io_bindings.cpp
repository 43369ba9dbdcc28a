// SPDX-License-Identifier: GPL-3.0-or-later
// import_balls() and write_gltf() for Python: the importers and the glTF exporter.
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <ballmesh/exporters/gltf.h>
#include <ballmesh/importers/import.h>

#include "ball_arrays.h"
#include "bindings.h"
#include "mesh_object.h"
#include "python_context.h"
#include "status_error.h"

namespace py = pybind11;

namespace ballmesh::python {

namespace {

py::object import_file(const py::object& path, const std::string& format, int level, bool inner_nodes,
                       bool drop_hydrogens, bool drop_waters, bool first_model_only, bool first_altloc_only,
                       double spacing, std::size_t max_balls, std::size_t max_bytes, std::size_t max_line_bytes,
                       bool with_report) {
  importers::ImportOptions options;
  if (!importers::parse_format_name(format, options.format))
    invalid_argument("format: unknown format \"" + format +
                     "\" (auto, xyzr, csv, pqr, pdb, sph, sofa-sph, ma, gltf or json)");
  options.sphere_tree.level = level;
  options.sphere_tree.inner_nodes = inner_nodes;
  options.pdb.drop_hydrogens = drop_hydrogens;
  options.pdb.drop_waters = drop_waters;
  options.pdb.first_model_only = first_model_only;
  options.pdb.first_altloc_only = first_altloc_only;
  options.medial_axis.spacing = spacing;
  options.medial_axis.max_balls = max_balls;
  options.max_bytes = max_bytes;
  options.max_line_bytes = max_line_bytes;
  const std::string file = path_text(path);
  Balls balls;
  importers::ImportReport report;
  Status status;
  {
    py::gil_scoped_release released;
    status = importers::import_balls_file(file, options, balls, &report);
  }
  check(status);
  py::array_t<double> out = array_from(std::move(balls.xyzr), 4);
  if (!with_report) return std::move(out);
  py::dict r;
  r["format"] = importers::format_name(report.format);
  r["balls"] = report.balls;
  r["skipped"] = report.skipped;
  py::list reasons;
  for (const auto& [why, count] : report.skip_reasons) reasons.append(py::make_tuple(why, count));
  r["skip_reasons"] = reasons;
  r["notes"] = report.notes;
  return py::make_tuple(out, r);
}

exporters::NormalMode normal_mode(const std::string& name) {
  if (name == "exact") return exporters::NormalMode::Exact;
  if (name == "smooth") return exporters::NormalMode::Smooth;
  if (name == "none") return exporters::NormalMode::None;
  invalid_argument("normals: expected \"exact\", \"smooth\" or \"none\", got \"" + name + "\"");
}

exporters::Encoding encoding_of(const std::string& name) {
  if (name == "float") return exporters::Encoding::Float;
  if (name == "quantized") return exporters::Encoding::Quantized;
  if (name == "draco") return exporters::Encoding::Draco;
  if (name == "meshopt") return exporters::Encoding::Meshopt;
  invalid_argument("encoding: expected \"float\", \"quantized\", \"draco\" or \"meshopt\", got \"" + name + "\"");
}

exporters::Colliders colliders_of(const std::string& name) {
  if (name == "none") return exporters::Colliders::None;
  if (name == "balls") return exporters::Colliders::Balls;
  if (name == "mesh") return exporters::Colliders::Mesh;
  invalid_argument("colliders: expected \"none\", \"balls\" or \"mesh\", got \"" + name + "\"");
}

py::dict write(const py::object& path, const py::object& mesh, const py::object& balls, const std::string& normals,
               const std::string& encoding, const py::object& binary, bool ball_attribute, bool optimize_order,
               const std::string& colliders, double max_position_error, int draco_position_bits,
               int draco_normal_bits, int draco_speed, const py::object& origin, const py::object& measured_error) {
  const std::string file = path_text(path);
  const MeshObject* written = nullptr;
  if (py::isinstance<MeshObject>(mesh)) written = &mesh.cast<const MeshObject&>();
  if (!written || !written->built)
    invalid_argument("mesh: expected a ballmesh.Mesh from build_mesh (its statistics go into the file)");
  const BallArrays given = balls_from_python(balls, py::none(), py::none());
  const BuildStats& stats = written->stats;
  // Said in the mesh's terms (the exporter itself refuses a triangle ball past the balls given).
  if (given.view.count != stats.balls)
    invalid_argument("balls: the mesh was built from " + std::to_string(stats.balls) + " balls, got " +
                     std::to_string(given.view.count));
  exporters::GltfOptions options;
  const auto dot = file.rfind('.');
  const std::string extension = dot == std::string::npos ? "" : file.substr(dot + 1);
  if (binary.is_none()) {
    if (extension != "glb" && extension != "gltf")
      invalid_argument(file + ": expected a .glb or .gltf path (or binary=True/False)");
    options.binary = extension == "glb";
  } else {
    options.binary = py::bool_(binary);
  }
  options.normals = normal_mode(normals);
  options.encoding = encoding_of(encoding);
  options.ball_attribute = ball_attribute;
  options.optimize_order = optimize_order;
  options.colliders = colliders_of(colliders);
  options.draco_position_bits = draco_position_bits;
  options.draco_normal_bits = draco_normal_bits;
  options.draco_speed = draco_speed;
  if (!origin.is_none()) {
    std::vector<double> o;
    real_matrix(origin, 1, "origin", o);
    if (o.size() != 3) invalid_argument("origin: expected 3 numbers (the shared origin of tiles), or None");
    options.shared_origin = true;
    for (int k = 0; k < 3; ++k) options.origin[k] = o[std::size_t(k)];
  }
  // What the command line writes (ballmesh convert): the build's mode and tolerance, the
  // validator's deviation when measured, and compression adding at most a tenth of the
  // tolerance (paper mode: 1e-4 of the diagonal) unless asked otherwise.
  options.ball_count = stats.balls;
  options.mode = stats.tolerance_used > 0 ? "tolerance" : "paper";
  options.tolerance = stats.tolerance_used;
  if (!measured_error.is_none()) options.measured_error = measured_error.cast<double>();
  options.max_position_error = max_position_error > 0      ? max_position_error
                               : stats.tolerance_used > 0 ? 0.1 * stats.tolerance_used
                                                          : 1e-4 * stats.diagonal;
  exporters::GltfReport report;
  Status status;
  {
    py::gil_scoped_release released;
    status = exporters::write_gltf(file, written->mesh, given.view, options, &report);
  }
  check(status);
  py::dict r;
  r["vertices"] = report.vertices;
  r["triangles"] = report.triangles;
  r["collapsed_triangles"] = report.collapsed_triangles;
  r["bytes"] = report.bytes;
  r["position_error_bound"] = report.position_error_bound;
  r["order_optimized"] = report.order.optimized;
  r["acmr_before"] = report.order.before.acmr;
  r["acmr_after"] = report.order.after.acmr;
  r["uncompressed_bytes"] = report.uncompressed_bytes;
  r["float_positions"] = report.float_positions;
  return r;
}

}  // namespace

void register_io(py::module_& m) {
  m.def("import_balls", &import_file, py::arg("path"), py::kw_only(), py::arg("format") = "auto",
        py::arg("level") = -1, py::arg("inner_nodes") = false, py::arg("drop_hydrogens") = false,
        py::arg("drop_waters") = true, py::arg("first_model_only") = true, py::arg("first_altloc_only") = true,
        py::arg("spacing") = 0.0, py::arg("max_balls") = std::size_t(10'000'000),
        py::arg("max_bytes") = std::size_t(1) << 31, py::arg("max_line_bytes") = std::size_t(1) << 20,
        py::arg("report") = false,
        R"(Reads a ball proxy file (C++ ballmesh::importers::import_balls_file).

path: str or os.PathLike. format: "auto" (by content, then extension), "xyzr", "csv",
    "pqr", "pdb", "sph" (sphere tree), "sofa-sph", "ma" (medial axis), "gltf" (sphere
    colliders) or "json".
level, inner_nodes: sphere trees: the level read (-1 = deepest, 0 = root), and whether
    the levels above it are read too.
drop_hydrogens, drop_waters, first_model_only, first_altloc_only: PDB records kept.
spacing, max_balls: medial axes: the spacing of balls interpolated along edges and faces
    (0 = the file's vertices only), and the most balls made.
max_bytes, max_line_bytes: files and lines longer than these are refused.

Returns the balls, float64 (n, 4) of x, y, z, r; with report=True, (balls, report) where
report holds "format", "balls", "skipped", "skip_reasons" [(why, count)] and "notes".
Balls on a skeleton (glTF colliders on joints, JSON and CSV rigs) come at their rest pose;
import_rig gives their skeleton too. A bad file raises ParseError with .path and .line.)");
  m.def("write_gltf", &write, py::arg("path"), py::arg("mesh"), py::arg("balls"), py::kw_only(),
        py::arg("normals") = "exact", py::arg("encoding") = "float", py::arg("binary") = py::none(),
        py::arg("ball_attribute") = false, py::arg("optimize_order") = true, py::arg("colliders") = "none",
        py::arg("max_position_error") = 0.0, py::arg("draco_position_bits") = 0, py::arg("draco_normal_bits") = 10,
        py::arg("draco_speed") = 5, py::arg("origin") = py::none(), py::arg("measured_error") = py::none(),
        R"(Writes a built mesh as glTF (C++ ballmesh::exporters::write_gltf), as `ballmesh convert` does:
the same options give the same bytes.

path: .glb (binary) or .gltf (with a .bin beside it), or any name with binary=True/False.
    Written to a temporary file and renamed into place: never half a file.
mesh: a ballmesh.Mesh from build_mesh. balls: the balls it was built from ((n, 4)).
normals: "exact" (sphere normals, sharp creases), "smooth" or "none".
encoding: "float", "quantized" (KHR_mesh_quantization), "draco" (KHR_draco_mesh_compression)
    or "meshopt" (EXT_meshopt_compression).
ball_attribute: a per-vertex _BALL attribute. optimize_order: vertex-cache order.
colliders: "none", "balls" (KHR_implicit_shapes spheres) or "mesh".
max_position_error: the most the encoding may move a vertex, in the balls' units (0: a tenth
    of the build's tolerance; paper mode: 1e-4 of the diagonal).
draco_position_bits (0 = from max_position_error), draco_normal_bits, draco_speed (0..10).
origin: None, or the shared origin (x, y, z) tiles are stored about.
measured_error: the validator's deviation to record in the file (None: not measured).

Returns what was written: vertices, triangles, bytes, position_error_bound, ....)");
}

}  // namespace ballmesh::python
