// SPDX-License-Identifier: GPL-3.0-or-later
// ballmesh_viewer: look at a union of balls and its mesh, remesh with other settings, export
// the mesh as GLB. GLFW, OpenGL 3.3 core and Dear ImGui.
//
//   ballmesh_viewer [BALLS] [--screenshot OUT.png [--size WxH] [--no-ui] [--show balls|mesh|both]]
//                   [--animation N --time T [--remesh-poses]] [--frame K]
//
// BALLS may be a folder of ball files, one a frame in name order: the frames play remeshed
// (the Remesher: every frame the exact union's mesh) with the milliseconds each takes.
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <imgui.h>
#include <imgui_stdlib.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <ballmesh/exporters/png.h>
#include <ballmesh/render.h>

#include "camera.h"
#include "gl_renderer.h"
#include "viewer_state.h"

namespace {

using namespace ballmesh;
using namespace ballmesh::viewer;

struct App {
  ViewerState state;
  OrbitCamera camera;
  DrawSettings draw;
  std::string open_path, export_path = "mesh.glb";
  float log_tolerance = -3;  // relative tolerance 10^x of the diagonal
  int normals = 0, encoding = 0;  // export: exact/smooth/none, float/quantize/draco
  int uploaded = -1;
  bool playing = false;
  int animation = -1;  // -1: the rest pose
  float time = 0;
  // A folder of frames: the one shown (-1: frame 0 as opened), playback at 30 frames a
  // second of wall clock (or slower, when remeshing takes longer).
  int frame = -1;
  bool playing_frames = false;
  double frame_clock = 0;
};

void frame_camera(App& app) {
  const Balls& b = app.state.balls();
  glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
  for (std::size_t i = 0; i < b.size(); ++i) {
    const glm::dvec3 c(b.xyzr[4 * i], b.xyzr[4 * i + 1], b.xyzr[4 * i + 2]);
    lo = glm::min(lo, c - b.xyzr[4 * i + 3]);
    hi = glm::max(hi, c + b.xyzr[4 * i + 3]);
  }
  if (b.size() == 0) return;
  // The smallest sphere about the box centre that holds every ball: tighter than the box's.
  const glm::dvec3 centre = 0.5 * (lo + hi);
  double radius = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    radius = std::max(radius, glm::length(glm::dvec3(b.xyzr[4 * i], b.xyzr[4 * i + 1], b.xyzr[4 * i + 2]) - centre) + b.xyzr[4 * i + 3]);
  app.camera.frame(centre, radius);
}

void sync_scene(App& app, GlRenderer& renderer) {
  if (app.uploaded == app.state.generation()) return;
  renderer.upload(app.state.shown_balls(), app.state.shown_mesh(), app.state.shown_deviation());
  // The bar's top: the largest deviation, at least the tolerance (so a good mesh looks blue
  // to green rather than stretched to red by its own maximum).
  double top = app.state.stats().tolerance_used;
  for (const float d : app.state.shown_deviation()) top = std::max(top, double(d));
  app.draw.deviation_scale = top > 0 ? top : 1e-3 * app.state.stats().diagonal;
  app.uploaded = app.state.generation();
}

void section(const char* title) {
  ImGui::Separator();
  ImGui::TextDisabled("%s", title);
}

void colour_bar(double top) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const float w = ImGui::GetContentRegionAvail().x, h = 14;
  const int steps = 32;
  for (int k = 0; k < steps; ++k) {
    float c[3];
    deviation_colour((k + 0.5f) / steps, c);
    dl->AddRectFilled(ImVec2(at.x + w * k / steps, at.y), ImVec2(at.x + w * (k + 1) / steps, at.y + h),
                      ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], 1)));
  }
  ImGui::Dummy(ImVec2(w, h));
  ImGui::Text("0");
  ImGui::SameLine(std::max(0.0f, w - 90));
  ImGui::Text("%.3g", top);
}

void panel(App& app) {
  ViewerState& st = app.state;
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(430, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("ballmesh");
  ImGui::InputText("##file", &app.open_path);
  ImGui::SameLine();
  if (ImGui::Button("Open") && st.open(app.open_path)) {
    frame_camera(app);
    app.animation = -1;  // a new scene starts at its rest pose and first frame
    app.frame = -1;
    app.playing = app.playing_frames = false;
  }

  section("Show");
  ImGui::Checkbox("mesh", &app.draw.show_mesh);
  ImGui::SameLine();
  ImGui::Checkbox("balls", &app.draw.show_balls);
  ImGui::SameLine();
  ImGui::Checkbox("wireframe", &app.draw.wireframe);
  int n = app.draw.smooth_normals ? 1 : 0;
  ImGui::RadioButton("exact normals", &n, 0);
  ImGui::SameLine();
  ImGui::RadioButton("smooth normals", &n, 1);
  app.draw.smooth_normals = n == 1;
  ImGui::Checkbox("colour by deviation from the union", &app.draw.deviation_colours);
  if (app.draw.deviation_colours && (st.validated() || st.posed())) colour_bar(app.draw.deviation_scale);

  if (st.animated()) {
    section("Animation (skinned mesh, posed balls)");
    const auto& anims = st.rig().animations;
    std::string names = std::string("rest pose") + '\0';
    for (const auto& a : anims) names += (a.name.empty() ? std::string("(unnamed)") : a.name) + '\0';
    int choice = app.animation + 1;
    bool pose = ImGui::Combo("animation", &choice, names.c_str());
    app.animation = choice - 1;
    if (app.animation >= 0) {
      const auto& a = anims[std::size_t(app.animation)];
      pose |= ImGui::SliderFloat("time (s)", &app.time, float(a.start), float(a.end), "%.3f");
      ImGui::Checkbox("play", &app.playing);
      ImGui::SameLine();
      ImGui::Text("frame in %.1f ms", 1e3 * st.pose_seconds());
    } else {
      app.playing = false;
    }
    pose |= ImGui::Checkbox("remesh each pose exactly (Remesher)", &st.remesh_poses);
    if (st.remesh_poses && app.animation >= 0) ImGui::Text("remeshed in %.1f ms", 1e3 * st.remesh_seconds());
    if (pose) st.set_pose(app.animation, app.time);
  }

  if (st.frame_count() > 1) {
    section("Frames (remeshed exactly, Remesher)");
    int k = std::clamp(app.frame, 0, int(st.frame_count()) - 1);
    if (ImGui::SliderInt("frame", &k, 0, int(st.frame_count()) - 1)) {
      app.frame = k;
      st.set_frame(k);
    }
    ImGui::Checkbox("play frames", &app.playing_frames);
    ImGui::SameLine();
    ImGui::Text("%s", st.frame_name(std::size_t(k)).c_str());
    if (st.frame() >= 0)
      ImGui::Text("frame in %.1f ms (remesh %.1f ms)", 1e3 * st.pose_seconds(), 1e3 * st.remesh_seconds());
  } else {
    app.playing_frames = false;
  }

  section("Mesher");
  int mode = st.build.mode == MeshMode::Paper ? 1 : 0;
  bool changed = ImGui::RadioButton("tolerance", &mode, 0);
  ImGui::SameLine();
  changed |= ImGui::RadioButton("paper", &mode, 1);
  st.build.mode = mode == 1 ? MeshMode::Paper : MeshMode::Tolerance;
  ImGui::BeginDisabled(mode == 1);
  ImGui::SliderFloat("log10 tolerance", &app.log_tolerance, -4.0f, -1.0f, "%.2f");
  changed |= ImGui::IsItemDeactivatedAfterEdit();  // remesh once the slider is let go
  ImGui::EndDisabled();
  ImGui::Checkbox("validate", &st.validate);
  st.build.relative_tolerance = std::pow(10.0, double(app.log_tolerance));
  if (changed) st.start_rebuild();  // on a worker: the window stays live
  if (st.busy()) {
    ImGui::ProgressBar(float(st.progress()), ImVec2(-1, 0), "meshing");
  }
  const BuildStats& s = st.stats();
  ImGui::Text("%u balls (%u hidden), %zu vertices, %zu triangles", s.balls, s.hidden_balls, st.mesh().vertex_count(),
              st.mesh().triangle_count());
  ImGui::Text("%u patches; topology %u/%u/%u (components/tunnels/voids)", s.patches, s.topology.components,
              s.topology.tunnels, s.topology.voids);
  ImGui::Text("build %.3f s, tolerance %.3g", s.seconds_total, s.tolerance_used);
  if (st.validated()) {
    const ValidationReport& r = st.report();
    ImGui::TextColored(r.passed ? ImVec4(0.4f, 0.9f, 0.4f, 1) : ImVec4(1, 0.4f, 0.3f, 1), "validation %s (%.2f s)",
                       r.passed ? "passed" : "FAILED", st.seconds_validation());
    ImGui::Text("deviation max %.3g, p99 %.3g", r.deviation_max, r.deviation_p99);
    ImGui::Text("mesh to union %.3g, union to mesh %.3g", r.mesh_to_union_max, r.union_to_mesh_max);
    if (!r.passed) ImGui::TextWrapped("%s", r.failures.c_str());
  }

  section("Export GLB");
  ImGui::InputText("##export", &app.export_path);
  ImGui::Combo("normals", &app.normals, "exact\0smooth\0none\0");
  ImGui::Combo("encoding", &app.encoding, "float\0quantize (KHR_mesh_quantization)\0Draco\0");
  st.gltf.normals = app.normals == 0 ? exporters::NormalMode::Exact : app.normals == 1 ? exporters::NormalMode::Smooth
                                                                                      : exporters::NormalMode::None;
  st.gltf.encoding = app.encoding == 0 ? exporters::Encoding::Float : app.encoding == 1 ? exporters::Encoding::Quantized
                                                                                       : exporters::Encoding::Draco;
  if (ImGui::Button("Export")) st.export_glb(app.export_path);
  if (!st.message().empty())
    ImGui::TextColored(st.message_is_error() ? ImVec4(1, 0.4f, 0.3f, 1) : ImVec4(0.8f, 0.8f, 0.8f, 1), "%s",
                       st.message().c_str());
  ImGui::End();
}

void handle_mouse(App& app, GLFWwindow* window, double& last_x, double& last_y) {
  double x, y;
  glfwGetCursorPos(window, &x, &y);
  const double dx = x - last_x, dy = y - last_y;
  last_x = x;
  last_y = y;
  if (ImGui::GetIO().WantCaptureMouse) return;
  int w, h;
  glfwGetWindowSize(window, &w, &h);
  if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) app.camera.orbit(dx, dy);
  if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
      glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
    app.camera.pan(dx, dy, h);
}

double scroll_steps = 0;
void on_scroll(GLFWwindow*, double, double dy) { scroll_steps += dy; }

// The scene, right of the control panel when there is one and room for both.
void render_scene(App& app, GlRenderer& renderer, int width, int height, bool panel_shown) {
  const int left = panel_shown && width > 900 ? 450 : 0;
  glViewport(0, 0, width, height);
  glClearColor(0.93f, 0.94f, 0.96f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glViewport(left, 0, width - left, height);
  const double aspect = double(width - left) / std::max(height, 1);
  renderer.draw(glm::mat4(app.camera.view()), glm::mat4(app.camera.projection(aspect)), app.draw);
  glViewport(0, 0, width, height);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"ballmesh_viewer: balls, their mesh and its deviation; remesh and export GLB"};
  std::string input, screenshot, size = "1280x800", show = "mesh";
  bool no_ui = false;
  cli.add_option("balls", input, "a ball file (any format ballmesh convert reads)");
  cli.add_option("--screenshot", screenshot, "render one frame to this PNG and exit");
  cli.add_option("--size", size, "screenshot size, WxH (default 1280x800)");
  cli.add_flag("--no-ui", no_ui, "screenshot without the control panel");
  cli.add_option("--show", show, "what to draw at start: mesh (default), balls or both")
      ->check(CLI::IsMember({"mesh", "balls", "both"}));
  int start_animation = -1;
  double start_time = 0;
  cli.add_option("--animation", start_animation, "balls on an animated skeleton: pose this animation (0 = the first)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--time", start_time, "with --animation: at this time, in seconds");
  bool remesh_poses = false;
  cli.add_flag("--remesh-poses", remesh_poses, "with --animation: show the posed balls' exact mesh, not the skinned one");
  int start_frame = -1;
  cli.add_option("--frame", start_frame, "BALLS a folder of frames: show this frame (0 = the first), remeshed")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(cli, argc, argv);
  int width = 1280, height = 800;
  if (std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2 || width < 64 || height < 64 || width > 8192 || height > 8192) {
    std::fprintf(stderr, "ballmesh_viewer: error: --size must be WxH, 64 to 8192 each\n");
    return 1;
  }

  glfwSetErrorCallback([](int code, const char* what) { std::fprintf(stderr, "ballmesh_viewer: GLFW %d: %s\n", code, what); });
  if (!glfwInit()) {
    std::fprintf(stderr, "ballmesh_viewer: error: no display (GLFW could not start; set DISPLAY or use xvfb-run)\n");
    return 2;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  if (!screenshot.empty()) glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(width, height, "ballmesh viewer", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "ballmesh_viewer: error: no OpenGL 3.3 core context\n");
    glfwTerminate();
    return 2;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  glfwSetScrollCallback(window, on_scroll);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left behind
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int code = 0;
  {
    GlRenderer renderer;
    App app;
    app.draw.show_balls = show != "mesh";
    app.draw.show_mesh = show != "balls";
    app.open_path = input;
    if (!input.empty()) {
      if (app.state.open(input)) frame_camera(app);
      else std::fprintf(stderr, "ballmesh_viewer: error: %s\n", app.state.message().c_str());
      app.state.remesh_poses = remesh_poses;
      if (start_frame >= 0) {
        app.frame = start_frame;
        if (!app.state.set_frame(start_frame)) {
          std::fprintf(stderr, "ballmesh_viewer: error: %s\n", app.state.message().c_str());
          code = 2;
        }
      }
      if (start_animation >= 0) {
        app.animation = start_animation;
        app.time = float(start_time);
        if (!app.state.set_pose(start_animation, start_time)) {
          std::fprintf(stderr, "ballmesh_viewer: error: %s\n", app.state.message().c_str());
          code = 2;
        }
      }
      if (!screenshot.empty() && app.state.mesh().triangle_count() == 0) code = 2;
    }
    if (!screenshot.empty() && code == 0) {
      // One frame into an offscreen framebuffer of the requested size, then a PNG.
      GLuint fbo, colour, depth;
      glGenFramebuffers(1, &fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, fbo);
      glGenRenderbuffers(1, &colour);
      glBindRenderbuffer(GL_RENDERBUFFER, colour);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
      glGenRenderbuffers(1, &depth);
      glBindRenderbuffer(GL_RENDERBUFFER, depth);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        std::fprintf(stderr, "ballmesh_viewer: error: offscreen framebuffer incomplete\n");
        code = 3;
      } else {
        sync_scene(app, renderer);
        render_scene(app, renderer, width, height, !no_ui);
        // ImGui lays an auto-sized window out in its first frame and draws it from the
        // second: two frames, the second drawn.
        for (int pass = 0; pass < 2 && !no_ui; ++pass) {
          ImGui_ImplOpenGL3_NewFrame();
          ImGui_ImplGlfw_NewFrame();
          ImGui::GetIO().DisplaySize = ImVec2(float(width), float(height));
          ImGui::GetIO().DisplayFramebufferScale = ImVec2(1, 1);
          ImGui::NewFrame();
          panel(app);
          ImGui::Render();
          if (pass == 1) ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        }
        glFinish();
        Image image;
        image.width = width;
        image.height = height;
        std::vector<std::uint8_t> rgba(std::size_t(width) * std::size_t(height) * 4);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        image.rgb.resize(std::size_t(width) * std::size_t(height) * 3);
        for (int y = 0; y < height; ++y)  // OpenGL's rows run bottom up
          for (int x = 0; x < width; ++x)
            for (int k = 0; k < 3; ++k)
              image.rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3 + std::size_t(k)] =
                  rgba[(std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x)) * 4 + std::size_t(k)];
        if (Status st = exporters::write_png(screenshot, image); !st.ok()) {
          std::fprintf(stderr, "ballmesh_viewer: error: %s\n", st.message.c_str());
          code = 4;
        } else {
          std::printf("wrote %s (%dx%d)\n", screenshot.c_str(), width, height);
        }
      }
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glDeleteRenderbuffers(1, &colour);
      glDeleteRenderbuffers(1, &depth);
      glDeleteFramebuffers(1, &fbo);
    } else if (screenshot.empty()) {
      double last_x = 0, last_y = 0;
      glfwGetCursorPos(window, &last_x, &last_y);
      while (!glfwWindowShouldClose(window)) {
        glfwPollEvents();
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        panel(app);
        handle_mouse(app, window, last_x, last_y);
        if (scroll_steps != 0 && !ImGui::GetIO().WantCaptureMouse) app.camera.zoom(scroll_steps);
        scroll_steps = 0;
        if (app.state.poll()) {
          app.animation = -1;
          app.frame = -1;
        }
        if (app.playing_frames && app.state.frame_count() > 1) {
          app.frame_clock += ImGui::GetIO().DeltaTime;
          if (app.frame_clock >= 1.0 / 30.0 || app.frame < 0) {
            app.frame_clock = 0;
            app.frame = (app.frame + 1) % int(app.state.frame_count());
            app.state.set_frame(app.frame);
          }
        }
        if (app.playing && app.animation >= 0 && app.state.animated()) {
          // Wall-clock playback, looping over the animation's keys.
          const auto& a = app.state.rig().animations[std::size_t(app.animation)];
          const double length = std::max(a.end - a.start, 1e-6);
          app.time = float(a.start + std::fmod(app.time - a.start + ImGui::GetIO().DeltaTime, length));
          app.state.set_pose(app.animation, app.time);
        }
        sync_scene(app, renderer);
        ImGui::Render();
        int fw, fh;
        glfwGetFramebufferSize(window, &fw, &fh);
        render_scene(app, renderer, fw, fh, true);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        glfwSwapBuffers(window);
      }
    }
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}
