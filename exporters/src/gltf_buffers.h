// SPDX-License-Identifier: GPL-3.0-or-later
// Building a tinygltf model's one buffer: views 4-byte aligned, and accessors on them.
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace ballmesh::exporters::detail {

inline constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model) : model_(model) {}
  // target 0: no target (animation and skin data, Draco streams).
  int add_view(const void* bytes, std::size_t size, int stride, int target) {
    while (data_.size() % 4) data_.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data_.size();
    view.byteLength = size;
    view.byteStride = stride;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(bytes);
    data_.insert(data_.end(), p, p + size);
    model_.bufferViews.push_back(view);
    return int(model_.bufferViews.size() - 1);
  }
  std::vector<unsigned char> take() {
    while (data_.size() % 4) data_.push_back(0);
    return std::move(data_);
  }

 private:
  tinygltf::Model& model_;
  std::vector<unsigned char> data_;
};

inline int add_accessor(tinygltf::Model& model, int view, int component, int type, std::size_t count,
                        bool normalized, std::vector<double> min = {}, std::vector<double> max = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.byteOffset = 0;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.normalized = normalized;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  model.accessors.push_back(a);
  return int(model.accessors.size() - 1);
}

}  // namespace ballmesh::exporters::detail
