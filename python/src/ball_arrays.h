// SPDX-License-Identifier: GPL-3.0-or-later
// Balls given from Python as a BallsView: an (n, 4) array of x, y, z, r, or centres (n, 3)
// and radii (n,) apart.
#pragma once

#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <ballmesh/balls.h>

namespace ballmesh::python {

struct BallArrays {
  BallsView view;
  std::vector<double> copy;  // the balls as doubles, when they could not be viewed in place
  pybind11::object keep;     // the array viewed in place, held while the view is used
  bool copied = false;
};

// An (n, 4) float64 or float32 array whose rows hold x, y, z, r side by side (any row
// stride, e.g. a slice of a wider record array) is viewed without a copy; any other real
// dtype or layout, and centres with radii, are copied into doubles. Raises
// InvalidArgumentError for anything else (wrong shape, complex or object dtype, both forms
// or neither given).
BallArrays balls_from_python(const pybind11::object& balls, const pybind11::object& centers,
                             const pybind11::object& radii);

// The shape and strides of a C-order (rows, columns) array of `T`; columns 1: 1-D, of rows.
struct RowMajor {
  std::vector<pybind11::ssize_t> shape, strides;
};
template <typename T>
RowMajor row_major(std::size_t rows, std::size_t columns) {
  RowMajor out{{pybind11::ssize_t(rows)}, {pybind11::ssize_t(columns * sizeof(T))}};
  if (columns > 1) {
    out.shape.push_back(pybind11::ssize_t(columns));
    out.strides.push_back(pybind11::ssize_t(sizeof(T)));
  }
  return out;
}

// A (rows, columns) array of `T` viewing `data`, alive as long as `owner` (no copy);
// read-only, so that Python cannot change what the library owns.
template <typename T>
pybind11::array_t<T> view_of(const T* data, std::size_t rows, std::size_t columns, pybind11::handle owner) {
  const RowMajor layout = row_major<T>(rows, columns);
  pybind11::array_t<T> out(layout.shape, layout.strides, data, owner);
  out.attr("flags").attr("writeable") = false;
  return out;
}

// A new (rows, columns) array owning `values` (moved, not copied).
template <typename T>
pybind11::array_t<T> array_from(std::vector<T>&& values, std::size_t columns) {
  auto* owned = new std::vector<T>(std::move(values));
  pybind11::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  const std::size_t rows = columns ? owned->size() / columns : 0;
  const RowMajor layout = row_major<T>(rows, columns);
  return pybind11::array_t<T>(layout.shape, layout.strides, owned->data(), free_it);
}

// A path given from Python (str or os.PathLike) as the library takes it.
std::string path_text(const pybind11::object& path);

// Copies a (rows, columns) array of any real dtype into `out` (row-major doubles); raises
// InvalidArgumentError naming `what` when it is not such an array. columns 1: a 1-D array.
void real_matrix(const pybind11::object& value, std::size_t columns, const char* what, std::vector<double>& out);

}  // namespace ballmesh::python
