// SPDX-License-Identifier: GPL-3.0-or-later
#include "ball_arrays.h"

#include <string>

#include "status_error.h"

namespace py = pybind11;

namespace ballmesh::python {

namespace {

py::array as_array(const py::object& value, const char* what) {
  py::array a = py::array::ensure(value);
  if (!a) invalid_argument(std::string(what) + ": expected an array of numbers");
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    invalid_argument(std::string(what) + ": expected real numbers, got dtype " + std::string(py::str(a.dtype())));
  return a;
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

std::string path_text(const py::object& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

void real_matrix(const py::object& value, std::size_t columns, const char* what, std::vector<double>& out) {
  py::array a = as_array(value, what);
  const bool ok = columns == 1 ? a.ndim() == 1 : a.ndim() == 2 && std::size_t(a.shape(1)) == columns;
  if (!ok)
    invalid_argument(std::string(what) + ": expected shape " +
                     (columns == 1 ? std::string("(n,)") : "(n, " + std::to_string(columns) + ")") + ", got " +
                     shape_text(a));
  auto doubles = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!doubles) throw py::error_already_set();
  out.assign(doubles.data(), doubles.data() + doubles.size());
}

BallArrays balls_from_python(const py::object& balls, const py::object& centers, const py::object& radii) {
  BallArrays out;
  const bool apart = !centers.is_none() || !radii.is_none();
  if (balls.is_none() == !apart)
    invalid_argument(apart ? "give the balls either as one (n, 4) array or as centers and radii, not both"
                           : "no balls: give an (n, 4) array of x, y, z, r (or centers= and radii=)");
  if (apart) {
    if (centers.is_none() || radii.is_none()) invalid_argument("centers and radii go together: give both");
    std::vector<double> c, r;
    real_matrix(centers, 3, "centers", c);
    real_matrix(radii, 1, "radii", r);
    if (c.size() / 3 != r.size())
      invalid_argument("centers and radii differ in length: " + std::to_string(c.size() / 3) + " centres, " +
                       std::to_string(r.size()) + " radii");
    out.copy.resize(4 * r.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      for (int k = 0; k < 3; ++k) out.copy[4 * i + k] = c[3 * i + k];
      out.copy[4 * i + 3] = r[i];
    }
  } else {
    py::array a = as_array(balls, "balls");
    if (a.ndim() != 2 || a.shape(1) != 4)
      invalid_argument("balls: expected shape (n, 4) of x, y, z, r, got " + shape_text(a));
    const char kind = a.dtype().kind();
    const py::ssize_t item = a.itemsize();
    const bool in_place_type = kind == 'f' && (item == 8 || item == 4) && a.dtype().byteorder() != '>';
    if (in_place_type && a.strides(1) == item && a.strides(0) >= 4 * item && a.shape(0) > 0) {
      out.keep = a;
      out.view = item == 8 ? BallsView::from_doubles(static_cast<const double*>(a.data()), std::size_t(a.shape(0)),
                                                     std::size_t(a.strides(0)))
                           : BallsView::from_floats(static_cast<const float*>(a.data()), std::size_t(a.shape(0)),
                                                    std::size_t(a.strides(0)));
      return out;
    }
    real_matrix(a, 4, "balls", out.copy);
  }
  out.copied = true;
  out.view = BallsView::from_doubles(out.copy.data(), out.copy.size() / 4);
  return out;
}

}  // namespace ballmesh::python
