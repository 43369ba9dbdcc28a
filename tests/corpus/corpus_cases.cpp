// SPDX-License-Identifier: GPL-3.0-or-later
#include "corpus_cases.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <ballmesh/importers/import.h>
#include <ballmesh/importers/polar_balls.h>
#include <ballmesh/surface.h>

namespace ballmesh::corpus {
namespace {

namespace fs = std::filesystem;

// The files of one folder with one of these extensions, sorted by name.
std::vector<std::string> files_in(const std::string& folder, std::initializer_list<const char*> exts) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string ext = entry.path().extension().string();
    for (const char* e : exts)
      if (ext == e) out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string base_name(const std::string& path) { return fs::path(path).filename().string(); }

Case file_case(const std::string& path, const std::string& label, importers::ImportOptions options) {
  return {label, [path, options](Balls& out) { return importers::import_balls_file(path, options, out); }};
}

// Interpolated balls come a quarter of the median vertex radius apart. (A quarter of the
// smallest radius gives camilaceles-two_voxel_sizes 1.4 million balls, a minute a build.)
Status medial_spacing(const std::string& path, double& spacing) {
  Balls vertices;
  if (Status s = importers::import_balls_file(path, {}, vertices); !s.ok()) return s;
  std::vector<double> radii;
  for (std::size_t i = 0; i < vertices.size(); ++i) radii.push_back(vertices.xyzr[4 * i + 3]);
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  spacing = 0.25 * radii[radii.size() / 2];
  return Status::success();
}

Mesh surface_mesh(const importers::SurfaceInput& s) {
  Mesh m;
  m.positions = s.positions;
  m.triangles = s.triangles;
  return m;
}

}  // namespace

std::vector<Case> shared_file_cases(const std::string& data) {
  std::vector<Case> cases;
  for (const std::string& f : files_in(data + "/sph", {".sph"})) {
    // Bradshaw-O'Sullivan trees have four levels; SOFA's medial files read as sphere trees too.
    for (int level = 0; level < 4; ++level) {
      importers::ImportOptions o;
      o.sphere_tree.level = level;
      cases.push_back(file_case(f, "sph/" + base_name(f) + " level " + std::to_string(level), o));
    }
  }
  for (const std::string& f : files_in(data + "/sofa-sph", {".sph"}))
    cases.push_back(file_case(f, "sofa-sph/" + base_name(f), {}));
  for (const std::string& f : files_in(data + "/molecules", {".pqr", ".pdb"}))
    cases.push_back(file_case(f, "molecules/" + base_name(f), {}));
  for (const std::string& f : files_in(data + "/ma", {".ma"})) {
    cases.push_back(file_case(f, "ma/" + base_name(f), {}));
    cases.push_back({"ma/" + base_name(f) + " interpolated", [f](Balls& out) {
                       importers::ImportOptions o;
                       if (Status s = medial_spacing(f, o.medial_axis.spacing); !s.ok()) return s;
                       return importers::import_balls_file(f, o, out);
                     }});
  }
  return cases;
}

std::vector<Case> polar_cases(const std::string& data) {
  std::vector<std::string> surfaces = files_in(data + "/meshes", {".obj"});
  for (const std::string& f : files_in(data + "/ma", {".off"})) surfaces.push_back(f);
  std::vector<Case> cases;
  for (const std::string& f : surfaces) {
    const std::string label = "polar " + base_name(f);
    for (const std::uint32_t samples : {2000u, 8000u, 32000u, 0u}) {
      cases.push_back({label + (samples ? " " + std::to_string(samples / 1000) + "k" : std::string(" vertices")),
                       [f, samples](Balls& out) {
                         importers::SurfaceInput input;
                         if (Status s = importers::import_surface_file(f, input); !s.ok()) return s;
                         importers::PolarBallOptions po;
                         po.samples = samples;
                         return importers::polar_balls(input, po, out);
                       }});
    }
    cases.push_back({label + " 8k noisy", [f](Balls& out) {
                       importers::SurfaceInput input;
                       if (Status s = importers::import_surface_file(f, input); !s.ok()) return s;
                       SurfaceSamples samples;
                       if (Status s = sample_surface(surface_mesh(input), 8000, 1, samples); !s.ok()) return s;
                       double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
                       for (std::size_t i = 0; i < samples.positions.size(); ++i) {
                         lo[i % 3] = std::min(lo[i % 3], samples.positions[i]);
                         hi[i % 3] = std::max(hi[i % 3], samples.positions[i]);
                       }
                       const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
                       std::mt19937_64 rng(7);
                       std::normal_distribution<double> noise(0, 1e-3 * diag);
                       importers::SurfaceInput points;  // a point set without normals: power crust
                       points.positions = samples.positions;
                       for (double& x : points.positions) x += noise(rng);
                       return importers::polar_balls(points, {}, out);
                     }});
  }
  return cases;
}

Case random_case(std::size_t n, bool wide_radii, std::uint64_t seed) {
  const std::string name = "random " + std::to_string(n) + (wide_radii ? " wide" : " uniform") + " seed " +
                           std::to_string(seed);
  return {name, [n, wide_radii, seed](Balls& out) {
            std::mt19937_64 rng(seed);
            const double side = 30.0 * std::cbrt(double(n) / 20000.0);
            std::uniform_real_distribution<double> pos(0, side), uniform(0.6, 1.4),
                log_radius(std::log(0.05), std::log(2.0));
            out.xyzr.clear();
            for (std::size_t i = 0; i < n; ++i) {
              const double x = pos(rng), y = pos(rng), z = pos(rng);
              const double r = wide_radii ? std::exp(log_radius(rng)) : uniform(rng);
              out.xyzr.insert(out.xyzr.end(), {x, y, z, r});
            }
            return Status::success();
          }};
}

}  // namespace ballmesh::corpus
