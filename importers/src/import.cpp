// SPDX-License-Identifier: GPL-3.0-or-later
// Format detection and the import_balls() boundary: no exception leaves this file.
#include <ballmesh/importers/import.h>
#include <ballmesh/importers/rig.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <new>
#include <sstream>

#include "common/parsers.h"
#include "common/text.h"

namespace ballmesh::importers {
namespace {

struct Named {
  Format format;
  const char* name;
};
constexpr Named kNames[] = {{Format::Auto, "auto"},       {Format::Xyzr, "xyzr"},
                            {Format::Csv, "csv"},         {Format::Pqr, "pqr"},
                            {Format::Pdb, "pdb"},         {Format::SphereTree, "sph"},
                            {Format::SofaSph, "sofa-sph"}, {Format::MedialAxis, "ma"},
                            {Format::Gltf, "gltf"},       {Format::Json, "json"}};


// The first `n` lines that are not blank or '#' comments.
std::vector<std::string_view> first_lines(std::string_view bytes, std::size_t n) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  while (pos < bytes.size() && out.size() < n) {
    std::size_t end = bytes.find_first_of("\r\n", pos);
    if (end == std::string_view::npos) end = bytes.size();
    const std::string_view line = detail::trim(bytes.substr(pos, std::min<std::size_t>(end - pos, 4096)));
    if (!line.empty() && line.front() != '#') out.push_back(line);
    pos = end + 1;
  }
  return out;
}

bool all_numbers(const std::vector<std::string_view>& fields, std::size_t at_least) {
  if (fields.size() < at_least) return false;
  double d;
  for (std::size_t i = 0; i < at_least; ++i)
    if (!detail::to_double(fields[i], d)) return false;
  return true;
}

Format by_content(std::string_view bytes) {
  if (bytes.size() >= 4 && bytes.substr(0, 4) == "glTF") return Format::Gltf;
  const std::string_view head = detail::trim(bytes.substr(0, 1 << 16));
  if (!head.empty() && head.front() == '{') {
    if (head.find("\"asset\"") != std::string_view::npos) return Format::Gltf;
    if (head.find("\"balls\"") != std::string_view::npos || head.find("\"joints\"") != std::string_view::npos)
      return Format::Json;
    return Format::Auto;
  }
  const auto lines = first_lines(bytes, 3);
  if (lines.empty()) return Format::Auto;
  const auto f0 = detail::split(lines[0]);
  if (f0.empty()) return Format::Auto;
  if (f0[0] == "sph" || f0[0] == "sphe") return Format::SofaSph;
  for (const std::string_view l : first_lines(bytes, 64)) {
    if (l.rfind("ATOM", 0) == 0 || l.rfind("HETATM", 0) == 0) {
      // PDB has fixed columns with an element (77-78) or at least occupancy (55-60); PQR
      // ends in charge and radius.
      const auto f = detail::split(l);
      double d;
      const bool last_two_numbers = f.size() >= 10 && detail::to_double(f[f.size() - 1], d) &&
                                    detail::to_double(f[f.size() - 2], d);
      if (l.size() >= 78 && std::isalpha(static_cast<unsigned char>(l[77]))) return Format::Pdb;
      return last_two_numbers && l.size() < 78 ? Format::Pqr : Format::Pdb;
    }
    if (l.rfind("HEADER", 0) == 0 || l.rfind("CRYST1", 0) == 0) return Format::Pdb;
  }
  std::size_t n;
  if (f0.size() == 2 && detail::to_size(f0[0], n) && detail::to_size(f0[1], n)) return Format::SphereTree;
  if (f0.size() == 3 && detail::to_size(f0[0], n) && detail::to_size(f0[1], n) && detail::to_size(f0[2], n) &&
      lines.size() > 1 && lines[1].rfind("v ", 0) == 0)
    return Format::MedialAxis;
  if (all_numbers(f0, 4)) return Format::Xyzr;
  // A header line with an x column and a delimiter: CSV.
  if (lines[0].find_first_of(",;\t") != std::string_view::npos) return Format::Csv;
  return Format::Auto;
}

Format by_extension(std::string_view name) {
  const std::string ext = detail::lower_extension(name);
  if (ext == "xyzr" || ext == "xyz") return Format::Xyzr;
  if (ext == "csv" || ext == "tsv") return Format::Csv;
  if (ext == "pqr") return Format::Pqr;
  if (ext == "pdb" || ext == "ent") return Format::Pdb;
  if (ext == "sph") return Format::SphereTree;
  if (ext == "ma") return Format::MedialAxis;
  if (ext == "gltf" || ext == "glb") return Format::Gltf;
  if (ext == "json") return Format::Json;
  return Format::Auto;
}

}  // namespace

const char* format_name(Format format) noexcept {
  for (const Named& n : kNames)
    if (n.format == format) return n.name;
  return "unknown";
}

bool parse_format_name(std::string_view name, Format& out) noexcept {
  for (const Named& n : kNames)
    if (name == n.name) {
      out = n.format;
      return true;
    }
  return false;
}

namespace {
// Throws std::bad_alloc when memory runs out: import_balls reports that as such, not as an
// unknown format.
Format detect_or_throw(std::string_view name, std::string_view bytes) {
  const Format ext = by_extension(name);
  // Molecule files are told apart by extension first: their records look alike.
  if (ext == Format::Pqr || ext == Format::Pdb) return ext;
  const Format content = by_content(bytes);
  return content != Format::Auto ? content : ext;
}
}  // namespace

Format detect_format(std::string_view name, std::string_view bytes) noexcept {
  try {
    return detect_or_throw(name, bytes);
  } catch (...) {
    return Format::Auto;
  }
}

namespace {

void clear(Balls& out, Rig* rig) noexcept {
  out.xyzr.clear();
  out.joints.clear();
  if (rig) rig->clear();
}

Status import_impl(std::string_view bytes, const std::string& name, const ImportOptions& options, Balls& out,
                   ImportReport* report, Rig* rig) noexcept {
  clear(out, rig);
  try {
    if (bytes.size() > options.max_bytes)
      return {StatusCode::ParseError, name + ": larger than the " + std::to_string(options.max_bytes) +
                                          "-byte limit"};
    const Format format = options.format != Format::Auto ? options.format : detect_or_throw(name, bytes);
    if (bytes.empty()) return {StatusCode::ParseError, name + ": the file is empty"};
    if (format == Format::Auto)
      return {StatusCode::ParseError,
              name + ": unknown ball format (expected xyzr, csv, pqr, pdb, sph, sofa-sph, ma, gltf or json)"};
    ImportReport local;
    local.format = format;
    const detail::Source src{bytes, name, options, rig};
    switch (format) {
      case Format::Xyzr: detail::parse_xyzr(src, out, local); break;
      case Format::Csv: detail::parse_csv(src, out, local); break;
      case Format::Pqr: detail::parse_pqr(src, out, local); break;
      case Format::Pdb: detail::parse_pdb(src, out, local); break;
      case Format::SphereTree: detail::parse_sphere_tree(src, out, local); break;
      case Format::SofaSph: detail::parse_sofa_sph(src, out, local); break;
      case Format::MedialAxis: detail::parse_medial_axis(src, out, local); break;
      case Format::Gltf: detail::parse_gltf_spheres(src, out, local); break;
      case Format::Json: detail::parse_json_balls(src, out, local); break;
      case Format::Auto: break;
    }
    if (out.size() == 0) {
      clear(out, rig);
      return {StatusCode::ParseError, name + ": no balls in the file"};
    }
    if (!rig) out.joints.clear();
    local.balls = out.size();
    if (report) *report = std::move(local);
    return Status::success();
  } catch (const detail::ParseFailure& f) {
    clear(out, rig);
    return Status::failure(StatusCode::ParseError, f.message);
  } catch (const std::bad_alloc&) {
    clear(out, rig);
    return Status::failure(StatusCode::OutOfMemory, name, ": out of memory");
  } catch (const std::exception& e) {
    clear(out, rig);
    return Status::failure(StatusCode::ParseError, name, ": ", e.what());
  } catch (...) {
    clear(out, rig);
    return Status::failure(StatusCode::Internal, name, ": unexpected error while parsing");
  }
}

Status import_file_impl(const std::string& path, const ImportOptions& options, Balls& out, ImportReport* report,
                        Rig* rig) noexcept {
  clear(out, rig);
  try {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return {StatusCode::IoError, path + ": cannot open for reading"};
    const std::streamoff size = in.tellg();
    if (size < 0) return {StatusCode::IoError, path + ": cannot read (not a regular file?)"};
    if (std::size_t(size) > options.max_bytes)
      return {StatusCode::ParseError, path + ": larger than the " + std::to_string(options.max_bytes) +
                                          "-byte limit"};
    std::string bytes(std::size_t(size), '\0');
    in.seekg(0);
    in.read(bytes.data(), size);
    if (!in) return {StatusCode::IoError, path + ": read error"};
    return import_impl(bytes, path, options, out, report, rig);
  } catch (const std::bad_alloc&) {
    return Status::failure(StatusCode::OutOfMemory, path, ": out of memory");
  } catch (...) {
    return Status::failure(StatusCode::IoError, path, ": cannot read");
  }
}

}  // namespace

Status import_balls(std::string_view bytes, const std::string& name, const ImportOptions& options, Balls& out,
                    ImportReport* report) noexcept {
  return import_impl(bytes, name, options, out, report, nullptr);
}

Status import_balls_file(const std::string& path, const ImportOptions& options, Balls& out,
                         ImportReport* report) noexcept {
  return import_file_impl(path, options, out, report, nullptr);
}

Status import_rigged_balls(std::string_view bytes, const std::string& name, const ImportOptions& options, Balls& out,
                           Rig& rig, ImportReport* report) noexcept {
  return import_impl(bytes, name, options, out, report, &rig);
}

Status import_rigged_balls_file(const std::string& path, const ImportOptions& options, Balls& out, Rig& rig,
                                ImportReport* report) noexcept {
  return import_file_impl(path, options, out, report, &rig);
}

}  // namespace ballmesh::importers
