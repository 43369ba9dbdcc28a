// SPDX-License-Identifier: GPL-3.0-or-later
#include "tiles/tile_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <type_traits>
#include <utility>

#include "tiles/tile_plan.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the tile files are written as the machine stores them");

namespace ballmesh::detail {
namespace {

constexpr char kPlanMagic[8] = {'B', 'M', 'T', 'I', 'L', 'E', 'S', '1'};
constexpr char kInputMagic[8] = {'B', 'M', 'I', 'N', 'P', 'U', 'T', '1'};
constexpr char kOutputMagic[8] = {'B', 'M', 'T', 'I', 'L', 'E', 'O', '1'};
constexpr std::uint32_t kVersion = 1;
// tile-K.bin's own: 2 stores the owned triangles in canonical order (tile_run.cpp).
constexpr std::uint32_t kOutputVersion = 2;

// A ball of a tile as tiles.bin stores it.
struct BallRecord {
  double x, y, z, r;
  std::uint32_t id;
  std::uint8_t ring, pad[3];
};
static_assert(sizeof(BallRecord) == 40);

Status io_error(const std::string& path, const char* what) {
  return {StatusCode::IoError, path + ": " + what + (errno ? std::string(": ") + std::strerror(errno) : std::string())};
}

// A file written under a temporary name beside its target, renamed into place by commit().
class AtomicWriter {
 public:
  // mkstemp: tile processes on several machines may share the folder (and their pids).
  explicit AtomicWriter(const std::string& path) : path_(path), temp_(path + ".tmp-XXXXXX") {
    errno = 0;
    const int fd = ::mkstemp(temp_.data());
    if (fd < 0) return;
    if (::fchmod(fd, 0644) != 0 || !(file_ = ::fdopen(fd, "wb"))) {
      ::close(fd);
      return;
    }
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  }
  ~AtomicWriter() {
    if (file_) std::fclose(file_);
    if (!committed_) std::remove(temp_.c_str());
  }
  AtomicWriter(const AtomicWriter&) = delete;
  AtomicWriter& operator=(const AtomicWriter&) = delete;

  void bytes(const void* p, std::size_t n) {
    if (file_ && n && std::fwrite(p, 1, n, file_) != n) failed_ = true;
    written_ += n;
  }
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(std::uint64_t(v.size()));
    bytes(v.data(), v.size() * sizeof(T));
  }
  std::uint64_t written() const { return written_; }
  const std::string& temp_path() const { return temp_; }

  // Overwrites n bytes at `offset` (written before) and flushes: the file can then be read
  // back under temp_path() before it is committed.
  bool patch_and_flush(std::uint64_t offset, const void* p, std::size_t n) {
    if (!file_ || failed_) return false;
    if (std::fflush(file_) != 0 || std::fseek(file_, long(offset), SEEK_SET) != 0 ||
        std::fwrite(p, 1, n, file_) != n || std::fflush(file_) != 0 || std::fseek(file_, 0, SEEK_END) != 0)
      failed_ = true;
    return !failed_;
  }

  Status commit() {
    if (!file_) return io_error(temp_, "cannot be created");
    errno = 0;
    const bool flushed = std::fflush(file_) == 0 && !failed_ && ::fsync(::fileno(file_)) == 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!flushed || !closed) return io_error(temp_, "could not be written");
    if (std::rename(temp_.c_str(), path_.c_str()) != 0) return io_error(path_, "could not be renamed into place");
    committed_ = true;
    return Status::success();
  }

 private:
  std::string path_, temp_;
  std::FILE* file_ = nullptr;
  bool failed_ = false, committed_ = false;
  std::uint64_t written_ = 0;
};

// Reads a file front to back (or from an offset), refusing to read past its end.
class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {
    errno = 0;
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) return;
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
    if (std::fseek(file_, 0, SEEK_END) == 0) size_ = std::uint64_t(std::ftell(file_));
    std::fseek(file_, 0, SEEK_SET);
  }
  ~Reader() {
    if (file_) std::fclose(file_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  bool open() const { return file_ != nullptr; }
  bool ok() const { return error_.empty(); }
  // The first failure: the file, the byte and what was expected there.
  Status status() const { return {StatusCode::ParseError, error_}; }

  void seek(std::uint64_t offset) {
    if (!ok()) return;
    if (offset > size_ || std::fseek(file_, long(offset), SEEK_SET) != 0) {
      at_ = size_;
      return fail(("a tile's balls at byte " + std::to_string(offset) + " (the file is shorter than its index)").c_str());
    }
    at_ = offset;
  }
  void bytes(void* p, std::size_t n, const char* what) {
    if (!ok()) return;
    if (n > size_ - at_ || (n && std::fread(p, 1, n, file_) != n)) return fail(what);
    at_ += n;
  }
  template <class T>
  T get(const char* what) {
    T v{};
    bytes(&v, sizeof v, what);
    return v;
  }
  std::uint64_t at() const { return at_; }
  // Steps over an array, returning its count (0 on failure).
  template <class T>
  std::uint64_t skip_vector(const char* what) {
    const std::uint64_t n = get<std::uint64_t>(what);
    if (!ok()) return 0;
    if (n > (size_ - at_) / sizeof(T) || std::fseek(file_, long(n * sizeof(T)), SEEK_CUR) != 0) {
      fail(what);
      return 0;
    }
    at_ += n * sizeof(T);
    return n;
  }
  template <class T>
  void get_vector(std::vector<T>& v, const char* what) {
    const std::uint64_t n = get<std::uint64_t>(what);
    if (!ok()) return;
    if (n > (size_ - at_) / sizeof(T)) return fail(what);
    v.resize(std::size_t(n));
    bytes(v.data(), v.size() * sizeof(T), what);
  }
  void magic(const char (&expected)[8], const char* what) {
    char m[8];
    bytes(m, 8, what);
    if (ok() && std::memcmp(m, expected, 8) != 0) {
      at_ = 0;
      fail(what);
    }
  }
  void fail(const char* what) {
    if (ok()) error_ = path_ + ": at byte " + std::to_string(at_) + ", expected " + what;
  }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0, at_ = 0;
  std::string error_;
};

// FNV-1a, 64 bits.
std::uint64_t hash_bytes(const void* p, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ull) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 0x100000001b3ull;
  return h;
}

// The header as stored (without its key), and the key over it and the index.
struct StoredHeader {
  std::uint32_t version, tiles;
  std::uint64_t balls;
  std::uint8_t mode, pad[7];
  std::uint64_t max_triangles;
  double tolerance, merge_relative, merge_floor, merge_cap, diagonal, origin[3];
};

StoredHeader stored(const PlanHeader& h) {
  StoredHeader s{};
  s.version = kVersion;
  s.tiles = h.tiles;
  s.balls = h.balls;
  s.mode = std::uint8_t(h.mode);
  s.max_triangles = h.max_triangles;
  s.tolerance = h.tolerance;
  s.merge_relative = h.merge.relative;
  s.merge_floor = h.merge.floor_relative;
  s.merge_cap = h.merge.cap;
  s.diagonal = h.diagonal;
  for (int c = 0; c < 3; ++c) s.origin[c] = h.origin[c];
  return s;
}

std::uint64_t plan_key(const StoredHeader& s, const std::vector<PlanTile>& index) {
  std::uint64_t h = hash_bytes(&s, sizeof s);
  for (const PlanTile& t : index) {
    h = hash_bytes(&t.offset, sizeof t.offset, h);
    h = hash_bytes(&t.count, sizeof t.count, h);
    h = hash_bytes(&t.owned, sizeof t.owned, h);
  }
  return h;
}

// Where tiles.bin's first ball record lies, after the magic, header, key and index.
std::uint64_t first_record_offset(std::uint32_t tiles) {
  return sizeof kPlanMagic + sizeof(StoredHeader) + sizeof(std::uint64_t) + 16ull * tiles;
}

void put_plan_head(AtomicWriter& w, const StoredHeader& s, std::uint64_t key, const std::vector<PlanTile>& index) {
  w.bytes(kPlanMagic, sizeof kPlanMagic);
  w.put(s);
  w.put(key);
  for (const PlanTile& t : index) {
    w.put(t.offset);
    w.put(t.count);
    w.put(t.owned);
  }
}

}  // namespace

std::string plan_path(const std::string& directory) { return directory + "/tiles.bin"; }
std::string input_path(const std::string& directory) { return directory + "/input.bin"; }
std::string tile_output_path(const std::string& directory, std::uint32_t tile) {
  return directory + "/tile-" + std::to_string(tile) + ".bin";
}

Status write_plan(const std::string& directory, PlanHeader& header, const std::vector<Ball>& balls,
                  void (*gather)(void*, std::uint32_t, std::vector<std::uint32_t>&, std::vector<std::uint8_t>&),
                  void* user, std::vector<PlanTile>& index) {
  // The index comes before the balls, and its offsets need every tile's count: the tiles
  // are gathered twice, once to count and once to write, rather than held all at once.
  std::vector<std::uint32_t> ids;
  std::vector<std::uint8_t> ring;
  const StoredHeader s = stored(header);
  index.assign(header.tiles, PlanTile{});
  std::uint64_t offset = first_record_offset(header.tiles);
  for (std::uint32_t k = 0; k < header.tiles; ++k) {
    gather(user, k, ids, ring);
    index[k].offset = offset;
    index[k].count = std::uint32_t(ids.size());
    for (const std::uint8_t r : ring) index[k].owned += r == 0;
    offset += sizeof(BallRecord) * ids.size();
  }
  header.key = plan_key(s, index);

  AtomicWriter w(plan_path(directory));
  put_plan_head(w, s, header.key, index);
  std::vector<BallRecord> records;
  for (std::uint32_t k = 0; k < header.tiles; ++k) {
    gather(user, k, ids, ring);
    records.resize(ids.size());
    for (std::size_t x = 0; x < ids.size(); ++x) {
      const Ball& b = balls[ids[x]];
      records[x] = BallRecord{b.c.x, b.c.y, b.c.z, b.r, ids[x], ring[x], {0, 0, 0}};
    }
    w.bytes(records.data(), records.size() * sizeof(BallRecord));
  }
  return w.commit();
}

Status write_input(const std::string& directory, const BallsView& balls) {
  AtomicWriter w(input_path(directory));
  w.bytes(kInputMagic, sizeof kInputMagic);
  w.put(std::uint64_t(balls.count));
  for (std::size_t i = 0; i < balls.count; ++i) {
    double b[4];
    read_ball(balls, i, b);
    w.bytes(b, sizeof b);
  }
  return w.commit();
}

struct InputWriter::Impl {
  AtomicWriter writer;
  std::uint64_t count = 0;
  explicit Impl(const std::string& path) : writer(path) {}
};

InputWriter::InputWriter(const std::string& directory) : impl_(std::make_unique<Impl>(input_path(directory))) {
  impl_->writer.bytes(kInputMagic, sizeof kInputMagic);
  impl_->writer.put(std::uint64_t(0));  // the count, filled in by finish()
}
InputWriter::~InputWriter() = default;

void InputWriter::add(const double* xyzr, std::size_t balls) {
  impl_->writer.bytes(xyzr, 4 * sizeof(double) * balls);
  impl_->count += balls;
}

Status InputWriter::finish() {
  errno = 0;
  if (!impl_->writer.patch_and_flush(sizeof kInputMagic, &impl_->count, sizeof impl_->count))
    return io_error(impl_->writer.temp_path(), "could not be written");
  return Status::success();
}

const std::string& InputWriter::path() const { return impl_->writer.temp_path(); }
std::uint64_t InputWriter::header_bytes() { return sizeof kInputMagic + sizeof(std::uint64_t); }
Status InputWriter::commit() { return impl_->writer.commit(); }

Status write_plan_part(const std::string& path, const std::vector<std::uint32_t>& ids,
                       const std::vector<std::uint8_t>& ring, const std::vector<Ball>& balls) {
  std::vector<BallRecord> records(ids.size());
  for (std::size_t x = 0; x < ids.size(); ++x) {
    const Ball& b = balls[x];
    records[x] = BallRecord{b.c.x, b.c.y, b.c.z, b.r, ids[x], ring[x], {0, 0, 0}};
  }
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return io_error(path, "cannot be created");
  const bool written = std::fwrite(records.data(), sizeof(BallRecord), records.size(), f) == records.size();
  if (std::fclose(f) != 0 || !written) return io_error(path, "could not be written");
  return Status::success();
}

Status write_plan_from_parts(const std::string& directory, PlanHeader& header, std::vector<PlanTile>& index,
                             const std::vector<std::string>& parts) {
  const StoredHeader s = stored(header);
  std::uint64_t offset = first_record_offset(header.tiles);
  for (PlanTile& t : index) {
    t.offset = offset;
    offset += sizeof(BallRecord) * std::uint64_t(t.count);
  }
  header.key = plan_key(s, index);
  AtomicWriter w(plan_path(directory));
  put_plan_head(w, s, header.key, index);
  std::vector<unsigned char> buffer(std::size_t(1) << 20);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    errno = 0;
    std::FILE* f = std::fopen(parts[k].c_str(), "rb");
    if (!f) return io_error(parts[k], "cannot be opened");
    std::uint64_t copied = 0;
    for (std::size_t got; (got = std::fread(buffer.data(), 1, buffer.size(), f)) > 0; copied += got)
      w.bytes(buffer.data(), got);
    const bool read_error = std::ferror(f) != 0;
    std::fclose(f);
    if (read_error || copied != sizeof(BallRecord) * std::uint64_t(index[k].count))
      return io_error(parts[k], "could not be read back whole");
  }
  return w.commit();
}

Status read_plan(const std::string& directory, PlanHeader& header, std::vector<PlanTile>& index) {
  const std::string path = plan_path(directory);
  Reader r(path);
  if (!r.open()) return io_error(path, "cannot be opened (is this a folder written by `ballmesh tiles plan`?)");
  r.magic(kPlanMagic, "the magic 'BMTILES1' of a ballmesh tile plan");
  const StoredHeader s = r.get<StoredHeader>("the plan's header");
  const std::uint64_t key = r.get<std::uint64_t>("the plan's key");
  if (!r.ok()) return r.status();
  if (s.version != kVersion)
    return {StatusCode::ParseError, path + ": a tile plan of version " + std::to_string(s.version) +
                                        ", this ballmesh reads version " + std::to_string(kVersion)};
  if (s.tiles == 0 || s.tiles > s.balls || s.balls > 0xFFFFFFFEull || s.mode > 1)
    return {StatusCode::ParseError, path + ": the plan's header has " + std::to_string(s.tiles) + " tiles of " +
                                        std::to_string(s.balls) + " balls, mode " + std::to_string(s.mode) +
                                        " (expected 1 to balls tiles, mode 0 or 1)"};
  index.assign(s.tiles, PlanTile{});
  for (PlanTile& t : index) {
    t.offset = r.get<std::uint64_t>("a tile's offset in the index");
    t.count = r.get<std::uint32_t>("a tile's ball count in the index");
    t.owned = r.get<std::uint32_t>("a tile's owned ball count in the index");
  }
  if (!r.ok()) return r.status();
  if (plan_key(s, index) != key) return {StatusCode::ParseError, path + ": the header and index do not match their key (the file is damaged)"};
  header = PlanHeader{};
  header.tiles = s.tiles;
  header.balls = s.balls;
  header.mode = MeshMode(s.mode);
  header.max_triangles = s.max_triangles;
  header.tolerance = s.tolerance;
  header.merge.relative = s.merge_relative;
  header.merge.floor_relative = s.merge_floor;
  header.merge.cap = s.merge_cap;
  header.diagonal = s.diagonal;
  header.origin = Vec3(s.origin[0], s.origin[1], s.origin[2]);
  header.key = key;
  return Status::success();
}

Status read_plan_tile(const std::string& directory, const PlanHeader& header, const PlanTile& tile,
                      std::vector<std::uint32_t>& ids, std::vector<std::uint8_t>& ring, std::vector<Ball>& balls) {
  const std::string path = plan_path(directory);
  Reader r(path);
  if (!r.open()) return io_error(path, "cannot be opened");
  r.seek(tile.offset);
  std::vector<BallRecord> records(tile.count);
  r.bytes(records.data(), records.size() * sizeof(BallRecord), "a tile's balls (the file is shorter than its index)");
  if (!r.ok()) return r.status();
  ids.resize(tile.count);
  ring.resize(tile.count);
  balls.resize(tile.count);
  std::uint32_t owned = 0;
  for (std::size_t x = 0; x < records.size(); ++x) {
    const BallRecord& b = records[x];
    ids[x] = b.id;
    ring[x] = b.ring;
    balls[x] = Ball{Vec3(b.x, b.y, b.z), b.r};
    owned += b.ring == 0;
    if (b.id >= header.balls || (x > 0 && b.id <= ids[x - 1]) || b.ring > kHaloRings || !(b.r > 0))
      return {StatusCode::ParseError, path + ": at byte " + std::to_string(tile.offset + x * sizeof(BallRecord)) +
                                          ", expected a ball of ascending index below " + std::to_string(header.balls) +
                                          ", ring 0 to " + std::to_string(kHaloRings) + " and a positive radius"};
  }
  if (owned != tile.owned)
    return {StatusCode::ParseError, path + ": a tile holds " + std::to_string(owned) + " owned balls, its index says " +
                                        std::to_string(tile.owned)};
  return Status::success();
}

Status read_input(const std::string& directory, std::uint64_t balls, std::vector<double>& xyzr) {
  const std::string path = input_path(directory);
  Reader r(path);
  if (!r.open()) return io_error(path, "cannot be opened");
  r.magic(kInputMagic, "the magic 'BMINPUT1' of a tile plan's input balls");
  const std::uint64_t n = r.get<std::uint64_t>("the ball count");
  if (r.ok() && n != balls) r.fail(("the plan's ball count, " + std::to_string(balls)).c_str());
  xyzr.resize(4 * std::size_t(balls));
  r.bytes(xyzr.data(), xyzr.size() * sizeof(double), "the balls (x, y, z, r as doubles)");
  return r.ok() ? Status::success() : r.status();
}

Status write_tile_output(const std::string& directory, const PlanHeader& header, std::uint32_t tile,
                         const TileOutput& out) {
  AtomicWriter w(tile_output_path(directory, tile));
  w.bytes(kOutputMagic, sizeof kOutputMagic);
  w.put(kOutputVersion);
  w.put(tile);
  w.put(header.key);
  w.put_vector(out.ids);
  w.put_vector(out.ring);
  w.put_vector(out.positions);
  w.put_vector(out.vertex_balls);
  w.put_vector(out.shared);
  w.put_vector(out.triangles);
  w.put_vector(out.triangle_ball);
  w.put_vector(out.own_requests);
  w.put_vector(out.halo_requests);
  std::vector<std::uint32_t> edges;
  edges.reserve(2 * out.complex_edges.size());
  for (const auto& [i, j] : out.complex_edges) {
    edges.push_back(i);
    edges.push_back(j);
  }
  w.put_vector(edges);
  w.put_vector(out.isolated);
  w.put(out.euler);
  const BuildStats& st = out.stats;
  const std::uint32_t counts[] = {st.hidden_balls, st.exposed_balls, st.patches, st.loops,
                                  st.boundary_vertices, st.arcs, st.resampled_balls, st.filled_voids};
  w.bytes(counts, sizeof counts);
  w.put_vector(st.filled_void_boxes);
  const double seconds[] = {st.seconds_complex, st.seconds_triangulation, st.seconds_patches, st.seconds_total};
  w.bytes(seconds, sizeof seconds);
  return w.commit();
}

Status read_tile_output(const std::string& directory, const PlanHeader& header, std::uint32_t tile, TileOutput& out,
                        bool& found, TileMeshArrays* arrays, bool skip_mesh) {
  const std::string path = tile_output_path(directory, tile);
  out = TileOutput{};
  Reader r(path);
  found = r.open();
  if (!found) return errno == ENOENT ? Status::success() : io_error(path, "cannot be opened");
  r.magic(kOutputMagic, "the magic 'BMTILEO1' of a built tile");
  const auto version = r.get<std::uint32_t>("the version");
  const auto k = r.get<std::uint32_t>("the tile number");
  const auto key = r.get<std::uint64_t>("the plan's key");
  if (!r.ok()) return r.status();
  if (version != kOutputVersion || k != tile || key != header.key)
    return {StatusCode::ParseError, path + ": built for " + (k != tile ? "tile " + std::to_string(k) : std::string("another plan")) +
                                        " (or by another version); run `ballmesh tiles build` for tile " +
                                        std::to_string(tile) + " again"};
  r.get_vector(out.ids, "the tile's ball indices");
  r.get_vector(out.ring, "the tile's rings");
  TileMeshArrays where;
  if (skip_mesh) {
    // Each offset is the array's count's, 8 bytes before its first element.
    where.positions = r.at() + 8;
    where.vertex_count = r.skip_vector<Vec3>("the vertex positions");
    where.vertex_balls = r.at() + 8;
    const std::uint64_t balls = r.skip_vector<std::uint32_t>("the vertices' balls");
    const std::uint64_t shared = r.skip_vector<std::uint8_t>("the shared-vertex flags");
    where.triangles = r.at() + 8;
    const std::uint64_t corners = r.skip_vector<std::uint32_t>("the triangles");
    where.triangle_ball = r.at() + 8;
    where.triangle_count = r.skip_vector<std::uint32_t>("the triangles' balls");
    if (r.ok() && (balls != 3 * where.vertex_count || shared != where.vertex_count ||
                   corners != 3 * where.triangle_count))
      return {StatusCode::ParseError, path + ": its arrays do not fit together (the file is damaged)"};
  } else {
    where.positions = r.at() + 8;
    r.get_vector(out.positions, "the vertex positions");
    where.vertex_balls = r.at() + 8;
    r.get_vector(out.vertex_balls, "the vertices' balls");
    r.get_vector(out.shared, "the shared-vertex flags");
    where.triangles = r.at() + 8;
    r.get_vector(out.triangles, "the triangles");
    where.triangle_ball = r.at() + 8;
    r.get_vector(out.triangle_ball, "the triangles' balls");
    where.vertex_count = out.positions.size();
    where.triangle_count = out.triangle_ball.size();
  }
  if (arrays) *arrays = where;
  r.get_vector(out.own_requests, "the owned balls' requests");
  r.get_vector(out.halo_requests, "the halo's requests");
  std::vector<std::uint32_t> edges;
  if (skip_mesh) r.skip_vector<std::uint32_t>("the complex's edges");  // (a join reads them tile by tile)
  else r.get_vector(edges, "the complex's edges");
  r.get_vector(out.isolated, "the isolated balls");
  out.euler = r.get<std::int64_t>("the Euler characteristic");
  std::uint32_t counts[8] = {};
  r.bytes(counts, sizeof counts, "the tile's counts");
  BuildStats& st = out.stats;
  r.get_vector(st.filled_void_boxes, "the filled voids' boxes");
  double seconds[4] = {};
  r.bytes(seconds, sizeof seconds, "the tile's seconds");
  if (!r.ok()) return r.status();
  // Sizes that must agree, so the join never reads out of bounds.
  const std::size_t v = out.positions.size();
  bool sizes = out.ring.size() == out.ids.size() && out.vertex_balls.size() == 3 * v && out.shared.size() == v &&
               out.triangles.size() == 3 * out.triangle_ball.size() && edges.size() % 2 == 0 &&
               // The owned triangles in canonical order (tile_run.cpp), which the join relies on.
               std::is_sorted(out.triangle_ball.begin(), out.triangle_ball.end()) &&
               st.filled_void_boxes.size() == 6 * std::size_t(counts[7]);
  for (const std::uint32_t t : out.triangles) sizes = sizes && t < v;
  for (const std::uint32_t b : out.triangle_ball) sizes = sizes && b < header.balls;
  for (const std::uint32_t b : out.vertex_balls) sizes = sizes && (b < header.balls || b == Mesh::no_ball);
  for (const std::uint32_t b : edges) sizes = sizes && b < header.balls;
  for (const std::uint32_t b : out.isolated) sizes = sizes && b < header.balls;
  if (!sizes) return {StatusCode::ParseError, path + ": its arrays do not fit together (the file is damaged)"};
  for (std::size_t e = 0; e < edges.size(); e += 2) out.complex_edges.emplace_back(edges[e], edges[e + 1]);
  st.hidden_balls = counts[0];
  st.exposed_balls = counts[1];
  st.patches = counts[2];
  st.loops = counts[3];
  st.boundary_vertices = counts[4];
  st.arcs = counts[5];
  st.resampled_balls = counts[6];
  st.filled_voids = counts[7];
  st.seconds_complex = seconds[0];
  st.seconds_triangulation = seconds[1];
  st.seconds_patches = seconds[2];
  st.seconds_total = seconds[3];
  out.status = Status::success();
  return Status::success();
}

ArrayCursor::ArrayCursor(std::string path, std::uint64_t offset, std::uint64_t count, std::size_t element_size,
                         std::size_t buffer_elements)
    : path_(std::move(path)),
      offset_(offset),
      count_(count),
      size_(element_size),
      capacity_(std::max<std::size_t>(1, buffer_elements)) {}

bool ArrayCursor::refill() {
  read_ += filled_;
  at_ = filled_ = 0;
  const std::size_t want = std::size_t(std::min<std::uint64_t>(capacity_, count_ - read_));
  buffer_.resize(capacity_ * size_);
  errno = 0;
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error_ = path_ + ": cannot be opened again: " + std::strerror(errno);
    return false;
  }
  std::size_t done = 0;
  const std::size_t bytes = want * size_;
  while (done < bytes) {
    const ssize_t got = ::pread(fd, buffer_.data() + done, bytes - done, off_t(offset_ + read_ * size_ + done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    done += std::size_t(got);
  }
  ::close(fd);
  if (done != bytes) {
    error_ = path_ + ": at byte " + std::to_string(offset_ + read_ * size_ + done) +
             ", expected the rest of an array it was read with (the file changed or is damaged)";
    return false;
  }
  filled_ = want;
  return true;
}

const unsigned char* ArrayCursor::next() {
  if (at_ == filled_) {
    if (!ok() || read_ + filled_ >= count_ || !refill()) return nullptr;
  }
  return buffer_.data() + size_ * at_++;
}

}  // namespace ballmesh::detail
