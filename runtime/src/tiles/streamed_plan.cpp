// SPDX-License-Identifier: GPL-3.0-or-later
// plan_tiles_streaming (ballmesh/tiles.h): the plan of plan_tiles, made in passes over the
// balls on disk instead of from all of them in memory. No exception leaves this file.
//
// Why a tile's halo can be found from the balls near its own box. A ball of ring r is r
// steps from an owned ball, each step between balls that meet: centres closer than
// (r_i + r_j)(1 + 1e-9) <= 2 rmax (1 + 1e-9). The rings are counted on the balls after the
// contact rule, which moves a ball onto a near-duplicate (at most sqrt(3) 1e-9 rmax away);
// whether it moves depends on a chain of such near-duplicates, no longer than the ball count
// n. So every ball of rings 0 to 3, and every ball its snapping depends on, lies within
// 6 rmax (1 + 1e-9) + (n + 2) sqrt(3) 1e-9 rmax of the tile's box of owned centres (as
// given), and a ball farther than that which the tile's copy snaps otherwise than the whole
// input would cannot meet ring 2. The contact rule, the meeting balls and the rings found
// among the balls within that margin (a few more, for rounding) are then the whole input's.

#include <ballmesh/tiles.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "detail/api_guard.h"
#include "detail/ball_check.h"
#include "detail/contact_rule.h"
#include "detail/meeting_balls.h"
#include "detail/mesh_union.h"
#include "detail/progress.h"
#include "tiles/out_of_core.h"
#include "tiles/streamed_split.h"
#include "tiles/tile_files.h"
#include "tiles/tile_plan.h"

namespace ballmesh {
namespace {

using detail::Ball;
using detail::SplitTree;
using detail::Vec3;

constexpr std::size_t kChunk = 65536;  // balls read at a time

// The "tiles" stage's progress: reading the balls to 0.1 (as far as the reader says it is,
// else a guess that nears 0.1 and never gets there), the passes over them to 0.5 (out of the
// most the split can take: ten a level and two more) and the tiles' halos to 1. Reported
// between chunks, so that a cancellation is seen within a percent of the stage.
constexpr double kPassesStart = 0.1, kTilesStart = 0.5;
bool report(detail::Progress& progress, double fraction) {
  constexpr std::size_t kScale = 1000000;
  return progress.report("tiles", std::size_t(fraction * kScale), kScale);
}

Status io_error(const std::string& path, const char* what) {
  return {StatusCode::IoError, path + ": " + what + (errno ? std::string(": ") + std::strerror(errno) : std::string())};
}

// input.bin's balls read back front to back, centres in the working frame (the subtraction
// read_working_frame makes, so the same bits).
class InputPass {
 public:
  InputPass(std::string path, std::uint64_t count, const Vec3& origin, std::uint32_t tiles, detail::Progress& progress)
      : path_(std::move(path)), count_(count), origin_(origin), progress_(&progress) {
    std::uint32_t levels = 0;
    while ((std::uint64_t(1) << levels) < tiles) ++levels;
    most_passes_ = 10 * levels + 2;  // a box pass, 8 digits and a collection a level; boxes; copies
  }

  // visit(id, ball) for every ball in order; Cancelled when the progress callback says stop
  // (asked between chunks).
  template <class F>
  Status each(F&& visit) const {
    detail::ArrayCursor cursor(path_, detail::InputWriter::header_bytes(), count_, 4 * sizeof(double), kChunk);
    for (std::uint64_t at = 0; at < count_; ++at) {
      if (at % kChunk == 0) {
        const double passes = std::min(double(passes_) + double(at) / double(count_), double(most_passes_));
        if (!report(*progress_, kPassesStart + (kTilesStart - kPassesStart) * passes / double(most_passes_)))
          return {StatusCode::Cancelled, "cancelled"};
      }
      const unsigned char* bytes = cursor.next();
      if (!bytes) return {StatusCode::IoError, cursor.error()};
      double b[4];
      std::memcpy(b, bytes, sizeof b);
      Ball ball{Vec3(b[0], b[1], b[2]), b[3]};
      ball.c -= origin_;
      visit(std::uint32_t(at), ball);
    }
    ++passes_;
    return Status::success();
  }

 private:
  std::string path_;
  std::uint64_t count_;
  Vec3 origin_;
  detail::Progress* progress_;
  mutable std::uint64_t passes_ = 0;
  std::uint64_t most_passes_ = 2;
};

// A ball as the copying to tiles stores it: working frame, before the contact rule.
struct Candidate {
  double x, y, z, r;
  std::uint32_t id, pad;
};
static_assert(sizeof(Candidate) == 40);

// The files of a plan in the making, removed when it ends, whichever way.
struct TemporaryFiles {
  std::vector<std::string> paths;
  ~TemporaryFiles() {
    for (const std::string& p : paths) std::remove(p.c_str());
  }
};

Status append(const std::string& path, bool first, const std::vector<Candidate>& records) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), first ? "wb" : "ab");
  if (!f) return io_error(path, "cannot be written");
  const bool written = std::fwrite(records.data(), sizeof(Candidate), records.size(), f) == records.size();
  if (std::fclose(f) != 0 || !written) return io_error(path, "could not be written");
  return Status::success();
}

Status read_candidates(const std::string& path, std::vector<Candidate>& out) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return io_error(path, "cannot be read back");
  out.clear();
  std::vector<Candidate> chunk(kChunk);
  for (std::size_t got; (got = std::fread(chunk.data(), sizeof(Candidate), chunk.size(), f)) > 0;)
    out.insert(out.end(), chunk.begin(), chunk.begin() + std::ptrdiff_t(got));
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  return failed ? io_error(path, "could not be read back") : Status::success();
}

// Every tile whose box of owned centres, widened by `margin`, holds `c`: down the split's
// tree, into each side the widened boxes below it can reach.
template <class F>
void tiles_near(const SplitTree& tree, const std::vector<Vec3>& lo, const std::vector<Vec3>& hi, std::uint32_t at,
                const Vec3& c, double margin, F&& found) {
  const SplitTree::Node& n = tree.nodes[at];
  if (n.axis < 0) {
    for (int a = 0; a < 3; ++a)
      if (c[a] < lo[n.tile][a] - margin || c[a] > hi[n.tile][a] + margin) return;
    found(n.tile);
    return;
  }
  // Left of the cut, centres are at most the cut's coordinate; right, at least.
  if (c[n.axis] - margin <= n.cut) tiles_near(tree, lo, hi, n.left, c, margin, found);
  if (c[n.axis] + margin >= n.cut) tiles_near(tree, lo, hi, n.right, c, margin, found);
}

}  // namespace

Status plan_tiles_streaming(Context& context, const BallReader& reader, const BuildOptions& options,
                            const StreamingPlanOptions& streaming, const std::string& directory,
                            TilePlanInfo* info) noexcept {
  return detail::guarded_call([&]() -> Status {
    if (!reader.read) return {StatusCode::InvalidArgument, "the ball reader has no read function"};
    if (streaming.tile_balls == 0 && options.tiles == 0)
      return {StatusCode::InvalidArgument, "a plan needs a tile count (BuildOptions::tiles) or balls per tile"};
    // The folder now, for input.bin's temporary; the plan before it is replaced only once every
    // ball has been read.
    {
      std::error_code ec;
      std::filesystem::create_directories(directory, ec);
      if (ec) return {StatusCode::IoError, directory + ": cannot create the folder: " + ec.message()};
    }
    detail::Progress progress(context.hooks());
    if (!progress.report("tiles", 0, 1)) return {StatusCode::Cancelled, "cancelled"};

    // 1. The balls into input.bin, checked as validate_balls checks them; their box.
    detail::InputWriter input(directory);
    std::vector<double> chunk(4 * kChunk);
    Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
    double rmax = 0;
    std::uint64_t n = 0;
    for (;;) {
      Status error = Status::success();
      const std::size_t got = reader.read(reader.user, chunk.data(), kChunk, &error);
      if (!error.ok()) return error;
      if (got == 0) break;
      if (got > kChunk)
        return {StatusCode::InvalidArgument, "the ball reader returned " + std::to_string(got) + " balls where " +
                                                 std::to_string(kChunk) + " were asked for"};
      if (n + got > 0xFFFFFFFEull) return {StatusCode::InvalidArgument, "a plan holds at most 2^32 - 2 balls"};
      for (std::size_t x = 0; x < got; ++x) {
        const double* b = &chunk[4 * x];
        if (Status st = detail::check_ball(b, n + x); !st.ok()) return st;
        const Vec3 c(b[0], b[1], b[2]);
        lo = glm::min(lo, c - b[3]);
        hi = glm::max(hi, c + b[3]);
        rmax = std::max(rmax, b[3]);
      }
      input.add(chunk.data(), got);
      n += got;
      const double read = reader.fraction_read ? std::clamp(reader.fraction_read(reader.user), 0.0, 1.0)
                                               : double(n) / double(n + 16 * kChunk);
      if (!report(progress, kPassesStart * read)) return {StatusCode::Cancelled, "cancelled"};
    }
    std::vector<double>().swap(chunk);
    if (n == 0) return {StatusCode::InvalidArgument, "no balls given"};
    const std::uint64_t tiles64 =
        streaming.tile_balls > 0 ? std::max<std::uint64_t>(1, (n + streaming.tile_balls - 1) / streaming.tile_balls)
                                 : options.tiles;
    if (tiles64 > n)
      return {StatusCode::InvalidArgument, "a plan needs 1 to " + std::to_string(n) +
                                               " tiles (one per ball at most), not " + std::to_string(tiles64)};
    const std::uint32_t tiles = std::uint32_t(tiles64);
    const Vec3 origin = 0.5 * (lo + hi);
    const double diagonal = glm::length(hi - lo);
    if (!std::isfinite(diagonal)) return {StatusCode::InvalidArgument, "the balls' extent overflows double precision"};
    BuildOptions fixed = options;
    fixed.tiles = tiles;
    detail::UnionMeshing meshing;
    if (Status st = detail::meshing_parameters(fixed, diagonal, meshing); !st.ok()) return st;
    if (Status st = input.finish(); !st.ok()) return st;
    if (Status st = detail::prepare_plan_folder(directory); !st.ok()) return st;
    const InputPass balls(input.path(), n, origin, tiles, progress);

    // 2. The k-d split, as the balls' tree of cuts.
    struct SplitPass {
      const InputPass* balls;
    } split_pass{&balls};
    detail::BallPass pass;
    pass.user = &split_pass;
    pass.run = [](void* user, void (*visit)(void*, std::uint32_t, const Vec3&), void* visit_user) {
      return static_cast<SplitPass*>(user)->balls->each(
          [&](std::uint32_t id, const Ball& b) { visit(visit_user, id, b.c); });
    };
    SplitTree tree;
    if (Status st = detail::split_streaming(pass, n, tiles, streaming.memory_bytes, tree); !st.ok()) return st;

    // 3. Each tile's box of owned centres.
    std::vector<Vec3> box_lo(tiles, Vec3(HUGE_VAL)), box_hi(tiles, Vec3(-HUGE_VAL));
    std::vector<std::uint32_t> owned(tiles, 0);
    if (Status st = balls.each([&](std::uint32_t id, const Ball& b) {
          const std::uint32_t k = tree.owner(b.c, id);
          box_lo[k] = glm::min(box_lo[k], b.c);
          box_hi[k] = glm::max(box_hi[k], b.c);
          ++owned[k];
        });
        !st.ok())
      return st;

    // 4. Each ball copied to the tiles it may be a halo ball of (the margin: see the top).
    const double sqrt3 = std::sqrt(3.0);
    const double margin = 6.0 * rmax * (1.0 + 1e-6) + double(n + 2) * sqrt3 * detail::kNearDuplicate * rmax * 1.01 +
                          1e-12 * diagonal;
    TemporaryFiles temporary;
    std::vector<std::string> candidates(tiles), parts(tiles);
    for (std::uint32_t k = 0; k < tiles; ++k) {
      candidates[k] = directory + "/.plan-halo-" + std::to_string(k) + ".tmp";
      parts[k] = directory + "/.plan-tile-" + std::to_string(k) + ".tmp";
      temporary.paths.push_back(candidates[k]);
      temporary.paths.push_back(parts[k]);
    }
    {
      // Half the memory for the buffers (each flushed to its tile's file when full), and at
      // least 16 balls a tile, however many tiles.
      const std::size_t per_tile =
          std::max<std::size_t>(16, std::size_t(streaming.memory_bytes / 2 / sizeof(Candidate) / tiles));
      std::vector<std::vector<Candidate>> buffers(tiles);
      std::vector<std::uint8_t> started(tiles, 0);
      Status failed = Status::success();
      auto flush = [&](std::uint32_t k) {
        if (buffers[k].empty() || !failed.ok()) return;
        failed = append(candidates[k], !started[k], buffers[k]);
        started[k] = 1;
        buffers[k].clear();
      };
      if (Status st = balls.each([&](std::uint32_t id, const Ball& b) {
            tiles_near(tree, box_lo, box_hi, 0, b.c, margin, [&](std::uint32_t k) {
              if (buffers[k].capacity() == 0) buffers[k].reserve(per_tile);
              buffers[k].push_back(Candidate{b.c.x, b.c.y, b.c.z, b.r, id, 0});
              if (buffers[k].size() >= per_tile) flush(k);
            });
          });
          !st.ok())
        return st;
      for (std::uint32_t k = 0; k < tiles; ++k) flush(k);
      if (!failed.ok()) return failed;
    }

    // 5. Each tile from its own copies: the contact rule, the meeting balls, the rings.
    std::vector<detail::PlanTile> index(tiles);
    {
      std::vector<Candidate> read;
      std::vector<Ball> near;
      std::vector<std::uint32_t> ids, owner, chosen, chosen_ids;
      std::vector<std::uint8_t> ring;
      std::vector<Ball> chosen_balls;
      for (std::uint32_t k = 0; k < tiles; ++k) {
        if (!report(progress, kTilesStart + (1 - kTilesStart) * double(k) / tiles))
          return {StatusCode::Cancelled, "cancelled"};
        if (Status st = read_candidates(candidates[k], read); !st.ok()) return st;
        std::remove(candidates[k].c_str());
        near.resize(read.size());
        ids.resize(read.size());
        owner.resize(read.size());
        std::uint32_t own = 0;
        for (std::size_t x = 0; x < read.size(); ++x) {
          near[x] = Ball{Vec3(read[x].x, read[x].y, read[x].z), read[x].r};
          ids[x] = read[x].id;
          // Not this tile's: any other number will do for gather_tile.
          owner[x] = tree.owner(near[x].c, ids[x]) == k ? k : k + 1;
          own += owner[x] == k;
        }
        std::vector<Candidate>().swap(read);
        if (own != owned[k])
          return {StatusCode::Internal, "tile " + std::to_string(k) + " met " + std::to_string(own) + " of its " +
                                            std::to_string(owned[k]) + " owned balls again"};
        detail::apply_contact_rule(near);
        detail::MeetingBalls meets;
        detail::find_meeting_balls(near, progress.hooks(), meets);
        detail::gather_tile(meets, owner, k, chosen, ring);
        meets = detail::MeetingBalls{};
        chosen_ids.resize(chosen.size());
        chosen_balls.resize(chosen.size());
        for (std::size_t x = 0; x < chosen.size(); ++x) {
          chosen_ids[x] = ids[chosen[x]];
          chosen_balls[x] = near[chosen[x]];
        }
        if (Status st = detail::write_plan_part(parts[k], chosen_ids, ring, chosen_balls); !st.ok()) return st;
        index[k].count = std::uint32_t(chosen.size());
        index[k].owned = own;
      }
    }

    // 6. tiles.bin from the tiles' parts, then input.bin into place.
    detail::PlanHeader header = detail::plan_header(options, tiles, n, meshing, origin);
    if (Status st = detail::write_plan_from_parts(directory, header, index, parts); !st.ok()) return st;
    if (Status st = input.commit(); !st.ok()) return st;
    if (info) detail::fill_info(header, index, *info);
    progress.report("tiles", 1, 1);
    return Status::success();
  });
}

}  // namespace ballmesh
