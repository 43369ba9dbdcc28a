// SPDX-License-Identifier: GPL-3.0-or-later
// Pixel statistics of a viewer screenshot (not a golden image): how much of the picture the
// object covers, how many shades it has, and whether it sits near the middle.
//
//   check_screenshot IMAGE.png MIN_COVER MAX_COVER
#include <stb/stb_image.h>

#include <cstdio>
#include <cstdlib>
#include <set>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: check_screenshot IMAGE.png MIN_COVER MAX_COVER\n");
    return 2;
  }
  int w = 0, h = 0, channels = 0;
  unsigned char* pixels = stbi_load(argv[1], &w, &h, &channels, 3);
  if (!pixels) {
    std::fprintf(stderr, "check_screenshot: cannot read %s\n", argv[1]);
    return 2;
  }
  // The background is the corner's colour.
  const unsigned char* bg = pixels;
  long object = 0;
  long x0 = w, x1 = -1, y0 = h, y1 = -1;
  std::set<int> shades;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = pixels + 3 * (long(y) * w + x);
      if (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) <= 6) continue;
      ++object;
      shades.insert((p[0] >> 2) << 12 | (p[1] >> 2) << 6 | (p[2] >> 2));
      if (x < x0) x0 = x;
      if (x > x1) x1 = x;
      if (y < y0) y0 = y;
      if (y > y1) y1 = y;
    }
  stbi_image_free(pixels);
  const double cover = double(object) / (double(w) * h);
  const double cx = 0.5 * (x0 + x1) / w, cy = 0.5 * (y0 + y1) / h;
  std::printf("%dx%d, object covers %.1f%%, %zu shades, centre at (%.2f, %.2f) of the frame\n", w, h, 100 * cover,
              shades.size(), cx, cy);
  const double lo = std::atof(argv[2]), hi = std::atof(argv[3]);
  bool ok = cover >= lo && cover <= hi;
  if (!ok) std::printf("FAIL: cover outside [%.3f, %.3f]\n", lo, hi);
  if (shades.size() < 50) {  // shading, not a flat silhouette
    std::printf("FAIL: fewer than 50 shades\n");
    ok = false;
  }
  if (cx < 0.35 || cx > 0.65 || cy < 0.35 || cy > 0.65) {
    std::printf("FAIL: the object is not framed in the middle\n");
    ok = false;
  }
  if (ok) std::printf("screenshot: ok\n");
  return ok ? 0 : 1;
}
