// SPDX-License-Identifier: GPL-3.0-or-later
// The ballmesh command line tool: argument parsing only, over the commands in convert.cpp.
#include <iostream>

#include <CLI/CLI.hpp>

#include <ballmesh/version.h>

#include "convert.h"
#include "tiles_command.h"

namespace {

const char* kFormats =
    "Ball files: xyzr, csv, pqr, pdb, sph (sphere tree), sofa-sph, ma (medial axis), gltf/glb\n"
    "(sphere colliders) or json, detected from content and extension (--format overrides).\n";
const char* kExitCodes =
    "Exit codes: 0 ok, 1 usage, 2 input unreadable, 3 build failed, 4 output not written,\n"
    "5 the mesh failed validation; a folder conversion exits with the number of failed files.\n";

void add_import_options(CLI::App* cmd, ballmesh::importers::ImportOptions& o, std::string& format, bool& keep_waters) {
  cmd->add_option("--format", format, "input format (auto, xyzr, csv, pqr, pdb, sph, sofa-sph, ma, gltf, json)")
      ->check([](const std::string& v) {
        ballmesh::importers::Format f;
        return ballmesh::importers::parse_format_name(v, f) ? std::string() : "unknown format '" + v + "'";
      });
  cmd->add_option("--sph-level", o.sphere_tree.level, "sphere-tree level to read (0 = root; default the deepest)");
  cmd->add_flag("--sph-inner", o.sphere_tree.inner_nodes, "also read the sphere tree's levels above --sph-level");
  cmd->add_flag("--pdb-no-hydrogens", o.pdb.drop_hydrogens, "PDB: drop hydrogens");
  cmd->add_flag("--pdb-keep-waters", keep_waters, "PDB: keep water molecules");
  cmd->add_option("--ma-spacing", o.medial_axis.spacing,
                  "medial axis: also interpolate balls along edges and faces this far apart")
      ->check(CLI::NonNegativeNumber);
}

void finish_import_options(ballmesh::importers::ImportOptions& o, const std::string& format, bool keep_waters) {
  ballmesh::importers::parse_format_name(format, o.format);
  o.pdb.drop_waters = !keep_waters;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ballmesh;
  CLI::App app{"ballmesh: the boundary of a union of balls as a closed triangle mesh"};
  app.set_version_flag("--version", std::string(version_string()));
  app.require_subcommand(1);
  app.footer(kExitCodes);

  // convert
  cli::ConvertSettings settings;
  std::string format = "auto";
  bool keep_waters = false;
  double tolerance = 0, relative = 0;
  bool paper = false;
  CLI::App* convert = app.add_subcommand("convert", "Mesh a ball file (or every ball file in a folder)");
  convert->footer(std::string(kFormats) +
                  "Output: .glb, .gltf (+ .bin), .ply (binary; --ascii for text) or .obj; for a folder,\n"
                  "OUTPUT is a folder and --output-format picks the kind.\n\n"
                  "Examples:\n"
                  "  ballmesh convert balls.xyzr mesh.glb\n"
                  "  ballmesh convert hero.sph hero.glb --validate --report hero.json\n"
                  "  ballmesh convert balls.xyzr small.glb --draco --ball-attribute\n"
                  "  ballmesh convert balls.xyzr web.glb --meshopt\n"
                  "  ballmesh convert balls.xyzr collision.glb --normals none --quantize --up z --scale 0.01\n"
                  "  ballmesh convert proxies/ meshes/ -j 2\n"
                  "  ballmesh convert balls.xyzr coarse.ply --paper\n"
                  "  ballmesh convert bunny.obj bunny.glb --from-surface --balls-out bunny.xyzr\n"
                  "  ballmesh convert cow.obj proxy.glb --from-surface --max-balls 60 --balls-out colliders.glb\n\n"
                  "--from-surface: INPUT is a mesh or point set (.ply, .obj, .off, .xyz, .pts, .gltf, .glb); the\n"
                  "balls are the inner polar balls of surface samples (Amenta and Kolluri). On a closed mesh they\n"
                  "are sampled adaptively until the union has the mesh's topology and lies within\n"
                  "--surface-tolerance of it, or the conversion fails saying what differs and where. --validate\n"
                  "then also measures the distance between the mesh and the input surface.\n\n" +
                  kExitCodes);
  convert->add_option("input", settings.input, "balls file, or a folder of them")->required();
  convert->add_option("output", settings.output, "mesh file (.glb, .gltf, .ply or .obj), or a folder")->required();
  add_import_options(convert, settings.import, format, keep_waters);
  auto* from_surface = convert->add_flag("--from-surface", settings.from_surface,
                    "INPUT is a surface (mesh or point set): mesh the union of its inner polar balls");
  std::string inside = "auto";
  auto* samples_option = convert->add_option("--samples", settings.surface.polar.samples,
                      "--from-surface: points sampled by area on a mesh in the first round (default 1000; with "
                      "--fixed-samples the only round, default 4000; 0: the mesh's vertices)")
      ->needs(from_surface);
  convert->add_option("--seed", settings.surface.polar.seed, "--from-surface: the sampling's seed (default 1)")
      ->needs(from_surface);
  convert->add_option("--inside", inside,
                      "--from-surface: how poles are told inside: auto (default), mesh, normals, powercrust")
      ->check(CLI::IsMember({"auto", "mesh", "normals", "powercrust"}))
      ->needs(from_surface);
  convert->add_option("--min-ball", settings.surface.polar.min_radius,
                      "--from-surface: drop balls smaller than this fraction of the diagonal (default 0)")
      ->check(CLI::Range(0.0, 0.999999))
      ->needs(from_surface);
  bool fixed_samples = false;
  convert->add_flag("--fixed-samples", fixed_samples,
                    "--from-surface: one round of --samples points, no adaptive sampling (the union's topology and "
                    "distance are then reported, not required)")
      ->needs(from_surface);
  auto* surface_rel = convert->add_option("--surface-tolerance", settings.surface.surface_tolerance,
                      "--from-surface: bound on the two-sided distance between the union and the surface, as a fraction "
                      "of the surface's diagonal (default 5e-3)")
      ->check(CLI::Range(1e-9, 0.999999))
      ->needs(from_surface);
  convert->add_option("--surface-tolerance-abs", settings.surface.surface_tolerance_abs,
                      "--from-surface: the same bound in input units")
      ->check(CLI::PositiveNumber)
      ->needs(from_surface)
      ->excludes(surface_rel);
  convert->add_option("--max-samples", settings.surface.max_samples,
                      "--from-surface: adaptive sampling gives up past this many samples (default 200000)")
      ->check(CLI::Range(4u, 100000000u))
      ->needs(from_surface);
  convert->add_option("--simplify", settings.surface.simplify,
                      "--from-surface: scale axis transform: grow the balls by S in [1, 4], keep the fewest that cover the "
                      "surface, shrink back (the topology is kept, the distance reported)")
      ->check(CLI::Range(1.0, 4.0))
      ->needs(from_surface);
  convert->add_option("--max-balls", settings.surface.max_balls,
                      "--from-surface: at most N balls, the fewest within the bound (or the smallest slack that fits N), "
                      "largest first")
      ->check(CLI::PositiveNumber)
      ->needs(from_surface);
  convert->add_option("--expect-genus", settings.surface.expect_genus,
                      "--from-surface, point sets and open meshes: the union must be one component of genus G, no void")
      ->check(CLI::NonNegativeNumber)
      ->needs(from_surface);
  convert->add_option("--balls-out", settings.balls_out,
                      "also write the balls meshed to this file: .xyzr, or .glb / .gltf (KHR_implicit_shapes sphere colliders)");
  auto* tol = convert->add_option("--tolerance", tolerance, "largest distance between mesh and union, in input units")
                  ->check(CLI::PositiveNumber);
  auto* rel = convert->add_option("--relative-tolerance", relative,
                                  "tolerance as a fraction of the bounding-box diagonal (default 1e-3)")
                  ->check(CLI::PositiveNumber);
  auto* pap = convert->add_flag("--paper", paper, "the seed paper's coarse surface: boundary vertices only");
  tol->excludes(rel);
  pap->excludes(tol);
  pap->excludes(rel);
  convert->add_flag("--ascii", settings.ascii_ply, "write ASCII PLY instead of binary");
  std::string normals = "exact";
  convert->add_option("--normals", normals, "glTF normals: exact (sphere normals, sharp creases; default), smooth, none")
      ->check(CLI::IsMember({"exact", "smooth", "none"}));
  bool quantize = false, draco = false, meshopt = false, no_optimize = false;
  auto* q = convert->add_flag("--quantize", quantize, "glTF with KHR_mesh_quantization (int16 positions)");
  auto* d = convert->add_flag("--draco", draco, "glTF with KHR_draco_mesh_compression");
  auto* m = convert->add_flag("--meshopt", meshopt,
                              "glTF with EXT_meshopt_compression over KHR_mesh_quantization (int16 positions on a grid "
                              "whose step adds at most a tenth of the tolerance, octahedral normals)");
  q->excludes(d);
  m->excludes(q);
  m->excludes(d);
  std::string colliders = "none";
  convert->add_option("--colliders", colliders,
                      "glTF collision geometry (KHR_physics_rigid_bodies): balls (KHR_implicit_shapes spheres), mesh "
                      "(the mesh itself), none (default)")
      ->check(CLI::IsMember({"none", "balls", "mesh"}));
  convert->add_option("--max-position-error", settings.gltf.max_position_error,
                      "glTF: the most the encoding may move a vertex (Draco's bits, meshopt's grid; default: a tenth "
                      "of the tolerance)")
      ->check(CLI::PositiveNumber);
  convert->add_option("--lod", settings.lod,
                      "glTF levels of detail, finest first: relative tolerances or paper, e.g. 1e-3,4e-3,1.6e-2,paper "
                      "(one GLB with MSFT_lod; the first level replaces the build's tolerance)")
      ->delimiter(',');
  convert->add_flag("--lod-files", settings.lod_files, "--lod: one file per level (OUTPUT-lodN.glb) instead of MSFT_lod");
  convert->add_option("--lod-close", settings.lod_close,
                      "--lod: the levels after the first mesh the balls grown by this much (input units), closing "
                      "tunnels and voids narrower than twice it; their error bound grows by it")
      ->check(CLI::PositiveNumber);
  bool lod_no_simplify = false;
  convert->add_flag("--lod-no-simplify", lod_no_simplify,
                    "--lod: each level after the first is the mesh at its tolerance, every triangle on one sphere "
                    "(default: the mesh at half of it, simplified against the union down to it)");
  convert->add_flag("--enclose", settings.enclose,
                    "an enclosing proxy: the mesh of the balls grown by twice the tolerance, checked to contain every "
                    "ball with each mesh point outside the union by at most that margin");
  convert->add_flag("--no-optimize", no_optimize,
                    "glTF: keep the build's triangle and vertex order (default: vertex-cache and vertex-fetch order)");
  convert->add_flag("--ball-attribute", settings.gltf.ball_attribute,
                    "glTF per-vertex _BALL: the index of the ball each vertex lies on");
  convert->add_option("--draco-bits", settings.gltf.draco_position_bits,
                      "Draco position quantization bits (default: from the tolerance)")
      ->check(CLI::Range(1, 30));
  convert->add_option("--draco-speed", settings.gltf.draco_speed, "Draco encoder speed, 0 smallest .. 10 fastest (default 5)")
      ->check(CLI::Range(0, 10));
  convert->add_option("--up", settings.up, "the input's up axis: y (glTF's, default) or z (turned to Y up)")
      ->check(CLI::IsMember({"y", "z"}));
  convert->add_option("--scale", settings.scale, "multiply coordinates and radii (e.g. 0.01 for cm to m)")
      ->check(CLI::PositiveNumber);
  convert->add_flag("--validate", settings.validate, "check the mesh with the Embree validator; exit 5 if it fails");
  convert->add_option("--max-error", settings.max_error,
                      "validation threshold in input units (default: the mesh tolerance)")
      ->check(CLI::PositiveNumber);
  convert->add_option("--report", settings.report, "write a JSON report of the conversion here");
  convert->add_option("--output-format", settings.output_format, "for a folder: glb (default), gltf, ply or obj")
      ->check(CLI::IsMember({"glb", "gltf", "ply", "obj"}));
  convert->add_option("-j,--jobs", settings.jobs, "for a folder: files converted at once (default 1)")
      ->check(CLI::Range(1, 256));
  convert->add_option("--threads", settings.threads,
                      "threads per build and validation (default 0: all cores; 1: no threads); same output")
      ->check(CLI::Range(0, 1024));
  convert->add_option("--max-triangles", settings.build.max_triangles,
                      "fail rather than emit more triangles than this (default 50000000)")
      ->check(CLI::PositiveNumber);
  convert->add_option("--tiles", settings.build.tiles,
                      "build in this many tiles, each with its own triangulation (default 0 and 1: untiled); same output")
      ->check(CLI::Range(0, 65536));
  convert->add_flag("--static", settings.static_mesh,
                    "balls on a skeleton: write the bind-pose mesh alone, not a skinned glTF");
  std::string blend_rule = "smooth";
  convert->add_option("--blend", blend_rule,
                      "skinned: how weights blend near arcs between joints: smooth (default), linear, rigid")
      ->check(CLI::IsMember({"smooth", "linear", "rigid"}));
  convert->add_option("--blend-width", settings.skin.width,
                      "skinned: the blend zone's reach as a fraction of each ball's radius (default 1)")
      ->check(CLI::Range(1e-6, 4.0));
  convert->add_flag("--keep-colliders", settings.keep_colliders,
                    "skinned: also write the balls as sphere colliders on their joints (KHR_implicit_shapes)");
  convert->add_flag("--json", settings.json, "print a JSON summary instead of text");
  convert->add_flag("-q,--quiet", settings.quiet, "print nothing on success");

  // validate
  cli::ValidateSettings vs;
  std::string vformat = "auto";
  bool vkeep = false;
  CLI::App* validate = app.add_subcommand("validate", "Check a mesh against the union of its balls");
  validate->footer(std::string("MESH: .glb or .gltf (plain, quantized or Draco-compressed), .obj, .ply or .off.\n"
                               "Fails (exit 5) on a deviation above --max-error, a one-sided ray, a parity or\n"
                               "inside/outside disagreement, a topology mismatch, or an open or non-manifold mesh.\n\n"
                               "Examples:\n  ballmesh validate balls.xyzr mesh.glb\n"
                               "  ballmesh validate balls.sph mesh.obj --max-error 0.01 --json\n\n") +
                   kExitCodes);
  validate->add_option("balls", vs.balls, "balls file")->required();
  validate->add_option("mesh", vs.mesh, "mesh file")->required();
  add_import_options(validate, vs.import, vformat, vkeep);
  validate->add_option("--max-error", vs.max_error,
                       "threshold in input units (default: the tolerance a ballmesh glTF records, else 1e-3 of the diagonal)")
      ->check(CLI::PositiveNumber);
  validate->add_flag("--json", vs.json, "print the report as JSON");
  auto* anim = validate->add_flag("--animations", vs.animations,
                    "BALLS is a rig, MESH its skinned glTF: validate every animation frame by frame");
  validate->add_option("--samples", vs.samples, "--animations: times checked between consecutive keys (default 3)")
      ->check(CLI::Range(0, 1000))
      ->needs(anim);
  validate->add_option("--fail-above", vs.fail_above,
                       "--animations: exit 5 when a frame deviates more than this (default: report only)")
      ->check(CLI::PositiveNumber)
      ->needs(anim);
  validate->add_option("--threads", vs.threads, "threads (default 0: all cores; 1: no threads); same report")
      ->check(CLI::Range(0, 1024));

  // render
  cli::RenderSettings rs;
  std::vector<std::string> render_files;
  bool render_paper = false;
  CLI::App* render = app.add_subcommand("render", "Draw the balls, a mesh and its deviation to a PNG");
  render->footer(std::string("Three panels: the balls, the mesh, the mesh coloured by its distance to the union.\n"
                             "Without MESH the mesh is built from the balls.\n\n"
                             "Examples:\n  ballmesh render balls.xyzr preview.png\n"
                             "  ballmesh render balls.xyzr mesh.glb preview.png\n"
                             "  ballmesh render rig.glb skinned.glb worst.png --animations\n\n") +
                 kExitCodes);
  render->add_option("files", render_files, "BALLS [MESH] OUT.png")->required()->expected(2, 3);
  render->add_flag("--paper", render_paper, "build the mesh in paper mode");
  auto* ranim = render->add_flag("--animations", rs.animations,
                                 "BALLS is a rig, MESH its skinned glTF: draw the worst frame of its animations");
  render->add_option("--samples", rs.samples, "--animations: times checked between consecutive keys (default 3)")
      ->check(CLI::Range(0, 1000))
      ->needs(ranim);

  // info
  cli::InfoSettings is;
  std::string iformat = "auto";
  bool ikeep = false;
  CLI::App* info = app.add_subcommand("info", "Describe a ball file: count, bounds, radii, topology");
  info->footer(std::string("Example:\n  ballmesh info balls.pqr\n\n") + kExitCodes);
  info->add_option("balls", is.balls, "balls file")->required();
  add_import_options(info, is.import, iformat, ikeep);
  info->add_flag("--json", is.json, "print JSON");

  // tiles
  CLI::App* tiles = app.add_subcommand("tiles", "Build in tiles, one process per tile (out of core, across machines)");
  tiles->require_subcommand(1);
  tiles->footer(std::string(
      "The tiles' joined mesh is the untiled build's, array for array (.ply and .obj are the bytes\n"
      "`ballmesh convert` writes; .glb and .gltf hold a mesh and node per tile, or with --single-mesh\n"
      "convert's bytes). Balls that do not fit in the plan's --memory stream to it (an .xyzr file is\n"
      "never all in memory). Each tile process reads only its tile and halo. The join streams\n"
      ".ply and .obj from the tiles to the file without holding the mesh (glTF, tilesets and\n"
      "--validate hold it).\n\n"
      "Example:\n"
      "  ballmesh tiles plan balls.xyzr -o plan --tile-balls 1000000\n"
      "  ballmesh tiles build plan 0        # ... for every tile K, anywhere, in any order\n"
      "  ballmesh tiles join plan mesh.ply  # or mesh.glb, or tileset/tileset.json (3D Tiles 1.1)\n"
      "  ballmesh tiles slurm plan          # job scripts: plan/slurm/submit.sh\n\n") + kExitCodes);
  cli::TilesPlanSettings tps;
  std::string tformat = "auto";
  bool tkeep = false, tpaper = false;
  double ttol = 0, trel = 0;
  CLI::App* tplan = tiles->add_subcommand("plan", "Split the balls into tiles with halos and write the plan folder");
  tplan->add_option("input", tps.input, "balls file")->required();
  tplan->add_option("-o,--output", tps.plan, "the plan folder (created; a plan there is replaced)")->required();
  auto* tcount = tplan->add_option("--tiles", tps.build.tiles, "this many tiles (a k-d split by count)")
                     ->check(CLI::Range(1u, 1u << 24));
  auto* tballs = tplan->add_option("--tile-balls", tps.tile_balls, "tiles of about this many owned balls each")
                     ->check(CLI::Range(1u, 0xFFFFFFFEu));
  tcount->excludes(tballs);
  add_import_options(tplan, tps.import, tformat, tkeep);
  auto* ttol_o = tplan->add_option("--tolerance", ttol, "largest distance between mesh and union, in input units")
                     ->check(CLI::PositiveNumber);
  auto* trel_o = tplan->add_option("--relative-tolerance", trel, "tolerance as a fraction of the diagonal (default 1e-3)")
                     ->check(CLI::PositiveNumber);
  auto* tpap_o = tplan->add_flag("--paper", tpaper, "the seed paper's coarse surface");
  ttol_o->excludes(trel_o);
  tpap_o->excludes(ttol_o);
  tpap_o->excludes(trel_o);
  tplan->add_option("--max-triangles", tps.build.max_triangles,
                    "the join fails rather than emit more triangles than this (default 50000000)")
      ->check(CLI::PositiveNumber);
  tplan->add_option("--memory", tps.memory_mib,
                    "MiB the plan may hold (default 1024): balls that need more with their meeting balls "
                    "(about 360 bytes each) stream to the plan, which then holds one tile's halo search and this")
      ->check(CLI::Range(std::uint64_t(1), std::uint64_t(1) << 30));
  tplan->add_flag("--stream", tps.stream, "stream the balls to the plan even when they fit in --memory (the same plan)");
  tplan->add_option("--threads", tps.threads, "threads (default 0: all cores)")->check(CLI::Range(0, 1024));
  tplan->add_flag("--json", tps.json, "print a JSON summary");
  tplan->add_flag("-q,--quiet", tps.quiet, "print nothing on success");

  cli::TilesBuildSettings tbs;
  bool tall = false;
  CLI::App* tbuild = tiles->add_subcommand("build", "Mesh one tile of a plan (reads only that tile and its halo)");
  tbuild->add_option("plan", tbs.plan, "the plan folder")->required();
  auto* tk = tbuild->add_option("tile", tbs.tile, "the tile, 0 to tiles - 1")->check(CLI::NonNegativeNumber);
  auto* tall_o = tbuild->add_flag("--all", tall, "every tile, one after the other, in this process");
  tk->excludes(tall_o);
  tbuild->add_option("--threads", tbs.threads, "threads (default 0: all cores)")->check(CLI::Range(0, 1024));
  tbuild->add_flag("--json", tbs.json, "print a JSON line per tile");
  tbuild->add_flag("-q,--quiet", tbs.quiet, "print nothing on success");

  cli::TilesJoinSettings tjs;
  std::string tnormals = "exact";
  CLI::App* tjoin = tiles->add_subcommand("join", "Join the built tiles into one mesh file or a 3D Tiles tileset");
  tjoin->add_option("plan", tjs.plan, "the plan folder")->required();
  tjoin->add_option("output", tjs.output,
                    ".ply or .obj (the whole mesh), .glb or .gltf (a mesh and node per tile), or a .json tileset "
                    "(tile GLBs in tiles/ beside it)")
      ->required();
  tjoin->add_flag("--single-mesh", tjs.single_mesh,
                  ".glb, .gltf: one mesh and node for the whole, the bytes `ballmesh convert` writes");
  tjoin->add_flag("--ascii", tjs.ascii_ply, "write ASCII PLY instead of binary");
  tjoin->add_option("--normals", tnormals, "glTF normals: exact (default), smooth, none")
      ->check(CLI::IsMember({"exact", "smooth", "none"}));
  tjoin->add_flag("--validate", tjs.validate,
                  "check the joined mesh with the Embree validator (in memory); exit 5 if it fails");
  tjoin->add_option("--max-error", tjs.max_error, "validation threshold in input units (default: the plan's tolerance)")
      ->check(CLI::PositiveNumber);
  tjoin->add_option("--threads", tjs.threads, "threads (default 0: all cores)")->check(CLI::Range(0, 1024));
  tjoin->add_flag("--json", tjs.json, "print a JSON summary");
  tjoin->add_flag("-q,--quiet", tjs.quiet, "print nothing on success");

  cli::TilesSlurmSettings tss;
  CLI::App* tslurm = tiles->add_subcommand("slurm", "Write Slurm job scripts: a job array of tiles, then the join");
  tslurm->add_option("plan", tss.plan, "the plan folder")->required();
  tslurm->add_option("-o,--output", tss.script, "folder for tiles.sbatch, join.sbatch and submit.sh (default PLAN/slurm)");
  tslurm->add_option("--mesh", tss.output, "what the join writes (default PLAN/mesh.ply)");
  tslurm->add_option("--ballmesh", tss.ballmesh, "the ballmesh executable on the cluster (default: this one)");
  tslurm->add_option("--partition", tss.partition, "Slurm partition (default: the cluster's)");
  tslurm->add_option("--time", tss.time, "time limit per task (default 01:00:00)");
  tslurm->add_option("--cpus", tss.cpus, "CPUs per task (default 2)")->check(CLI::Range(1, 1024));
  tslurm->add_option("--max-parallel", tss.max_parallel, "at most this many tiles at once (default: no limit)");
  tslurm->add_flag("-q,--quiet", tss.quiet, "print nothing on success");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? cli::kExitOk : cli::kExitUsage;
  }
  if (tplan->parsed()) {
    finish_import_options(tps.import, tformat, tkeep);
    if (ttol > 0) tps.build.tolerance = ttol;
    if (trel > 0) tps.build.relative_tolerance = trel;
    if (tpaper) tps.build.mode = MeshMode::Paper;
    return cli::tiles_plan(tps, std::cout, std::cerr);
  }
  if (tbuild->parsed()) {
    if (!tall && tk->count() == 0) {
      std::cerr << "ballmesh: error: tiles build: give a tile number or --all\n";
      return cli::kExitUsage;
    }
    if (tall) tbs.tile = -1;
    return cli::tiles_build(tbs, std::cout, std::cerr);
  }
  if (tjoin->parsed()) {
    tjs.gltf.normals = tnormals == "smooth" ? exporters::NormalMode::Smooth
                       : tnormals == "none" ? exporters::NormalMode::None
                                            : exporters::NormalMode::Exact;
    return cli::tiles_join(tjs, std::cout, std::cerr);
  }
  if (tslurm->parsed()) return cli::tiles_slurm(tss, std::cout, std::cerr);
  if (validate->parsed()) {
    finish_import_options(vs.import, vformat, vkeep);
    return cli::validate(vs, std::cout, std::cerr);
  }
  if (render->parsed()) {
    rs.input = render_files.front();
    rs.output = render_files.back();
    if (render_files.size() == 3) rs.mesh = render_files[1];
    if (render_paper) rs.build.mode = MeshMode::Paper;
    return cli::render(rs, std::cout, std::cerr);
  }
  if (info->parsed()) {
    finish_import_options(is.import, iformat, ikeep);
    return cli::info(is, std::cout, std::cerr);
  }
  if (tolerance > 0) settings.build.tolerance = tolerance;
  if (relative > 0) settings.build.relative_tolerance = relative;
  if (paper) settings.build.mode = MeshMode::Paper;
  settings.lod_simplify = !lod_no_simplify;
  finish_import_options(settings.import, format, keep_waters);
  ballmesh::importers::parse_inside_test_name(inside, settings.surface.polar.inside);
  if (fixed_samples) {
    settings.surface.adaptive = false;
    if (samples_option->count() == 0) settings.surface.polar.samples = 4000;
  }
  settings.progress = true;  // shown only when stderr is a terminal
  settings.gltf.normals = normals == "smooth" ? exporters::NormalMode::Smooth
                          : normals == "none" ? exporters::NormalMode::None
                                              : exporters::NormalMode::Exact;
  settings.skin.rule = blend_rule == "linear" ? BlendRule::Linear
                       : blend_rule == "rigid" ? BlendRule::Rigid
                                               : BlendRule::Smooth;
  settings.gltf.encoding = draco      ? exporters::Encoding::Draco
                           : quantize ? exporters::Encoding::Quantized
                           : meshopt  ? exporters::Encoding::Meshopt
                                      : exporters::Encoding::Float;
  settings.gltf.optimize_order = !no_optimize;
  settings.gltf.colliders = colliders == "balls" ? exporters::Colliders::Balls
                            : colliders == "mesh" ? exporters::Colliders::Mesh
                                                  : exporters::Colliders::None;
  return cli::convert(settings, std::cout, std::cerr);
}
