#include "scenes/Textures.h"

#include "core/SeededRng.h"
#include "core/Error.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace navbench::scenes {
namespace {

using Rgb = std::array<float, 3>;  // 0..255

/// Tileable value noise: `cells` x `cells` random lattice, smoothstep
/// interpolation, wrapping at the image border.
class Noise {
 public:
  Noise(SeededRng& rng, int cells) : cells_(cells), v_(static_cast<size_t>(cells * cells)) {
    for (float& x : v_) x = static_cast<float>(rng.unit());
  }
  /// u, v in texture units [0, 1) (wrap outside); result in [0, 1].
  float at(float u, float v) const {
    const float x = u * cells_, y = v * cells_;
    const float fx = std::floor(x), fy = std::floor(y);
    const int x0 = wrap(static_cast<int>(fx)), y0 = wrap(static_cast<int>(fy));
    const int x1 = wrap(x0 + 1), y1 = wrap(y0 + 1);
    float tx = x - fx, ty = y - fy;
    tx = tx * tx * (3 - 2 * tx);
    ty = ty * ty * (3 - 2 * ty);
    const float a = lerp(get(x0, y0), get(x1, y0), tx);
    const float b = lerp(get(x0, y1), get(x1, y1), tx);
    return lerp(a, b, ty);
  }

 private:
  int wrap(int i) const { return ((i % cells_) + cells_) % cells_; }
  float get(int x, int y) const { return v_[static_cast<size_t>(y * cells_ + x)]; }
  static float lerp(float a, float b, float t) { return a + (b - a) * t; }
  int cells_;
  std::vector<float> v_;
};

/// Fractal sum of tileable noise octaves starting at `cells`, result ~[0, 1].
class Fbm {
 public:
  Fbm(SeededRng& rng, int cells, int octaves) {
    for (int o = 0; o < octaves; ++o) layers_.emplace_back(rng, cells << o);
  }
  float at(float u, float v) const {
    float sum = 0, amp = 1, norm = 0;
    for (const Noise& n : layers_) {
      sum += amp * n.at(u, v);
      norm += amp;
      amp *= 0.5f;
    }
    return sum / norm;
  }

 private:
  std::vector<Noise> layers_;
};

Rgb hsv(float h, float s, float v) {
  // h in [0, 360), s, v in [0, 1] -> 0..255 RGB.
  h = std::fmod(h + 360.0f, 360.0f);
  const float c = v * s, x = c * (1 - std::fabs(std::fmod(h / 60.0f, 2.0f) - 1)), m = v - c;
  float r = 0, g = 0, b = 0;
  if (h < 60) { r = c; g = x; } else if (h < 120) { r = x; g = c; } else if (h < 180) { g = c; b = x; }
  else if (h < 240) { g = x; b = c; } else if (h < 300) { r = x; b = c; } else { r = c; b = x; }
  return {(r + m) * 255, (g + m) * 255, (b + m) * 255};
}

// Draw order. No expression below takes two draws in an order the language
// leaves open (function arguments are unsequenced), so every compiler makes
// the same textures. Where one call used to take several draws as arguments,
// the order kept is the one GCC gave them when the homes were recorded: the
// last argument first.

/// hsv() of a hue, saturation and value drawn from [h0, h1), [s0, s1) and
/// [v0, v1): the value first, then the saturation, then the hue.
Rgb drawHsv(SeededRng& rng, float h0, float h1, float s0, float s1, float v0, float v1) {
  const float v = rng.uniform(v0, v1);
  const float s = rng.uniform(s0, s1);
  return hsv(rng.uniform(h0, h1), s, v);
}

/// A point with x in [x0, x1] and y in [y0, y1]: y drawn first.
cv::Point drawPoint(SeededRng& rng, int x0, int x1, int y0, int y1) {
  const int y = rng.range(y0, y1);
  return {rng.range(x0, x1), y};
}

Rgb scale(const Rgb& c, float k) { return {c[0] * k, c[1] * k, c[2] * k}; }
Rgb mix(const Rgb& a, const Rgb& b, float t) {
  return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
}

cv::Scalar scalar(const Rgb& c) { return cv::Scalar(c[0], c[1], c[2]); }

void put(cv::Mat& img, int y, int x, const Rgb& c) {
  auto clamp8 = [](float v) { return static_cast<uint8_t>(std::clamp(v, 0.0f, 255.0f) + 0.5f); };
  img.at<cv::Vec3b>(y, x) = cv::Vec3b(clamp8(c[0]), clamp8(c[1]), clamp8(c[2]));
}

cv::Mat wood(SeededRng& rng, int n) {
  const Rgb base = drawHsv(rng, 18, 38, 0.35f, 0.7f, 0.45f, 0.85f);
  const int planks = rng.range(5, 7);  // rows of planks per tile
  Fbm grain(rng, 4, 4);
  Noise rings(rng, 8);
  std::vector<float> tone(static_cast<size_t>(planks * 4)), joint(static_cast<size_t>(planks));
  for (float& t : tone) t = rng.uniform(0.7f, 1.25f);
  for (float& j : joint) j = rng.uniform(0.15f, 0.85f);
  cv::Mat img(n, n, CV_8UC3);
  const float ph = 1.0f / planks;
  for (int y = 0; y < n; ++y) {
    const float v = (y + 0.5f) / n;
    const int row = std::min(planks - 1, static_cast<int>(v / ph));
    const float inrow = v / ph - row;
    for (int x = 0; x < n; ++x) {
      const float u = (x + 0.5f) / n;
      // Two planks per row, joints staggered per row (seamless: joints wrap).
      const float shifted = std::fmod(u + joint[static_cast<size_t>(row)], 1.0f);
      const int seg = shifted < 0.5f ? 0 : 1;
      const float inseg = std::fmod(shifted, 0.5f) * 2.0f;
      const float g = grain.at(u * 0.25f + row * 0.37f, v);
      const float stripe = 0.5f + 0.5f * std::sin((v * planks * 9.0f + g * 14.0f + rings.at(u, v) * 6.0f) * 3.14159f);
      float k = tone[static_cast<size_t>(row * 2 + seg)] * (0.75f + 0.35f * stripe);
      if (inrow < 0.06f || inrow > 0.94f || inseg < 0.012f || inseg > 0.988f) k *= 0.35f;  // gaps
      put(img, y, x, scale(base, k));
    }
  }
  return img;
}

cv::Mat tiles(SeededRng& rng, int n) {
  const int tiles_per_side = rng.range(3, 5);
  const int count = tiles_per_side * (rng.chance(0.3) ? 2 : 1);
  const Rgb a = drawHsv(rng, 0, 360, 0.05f, 0.5f, 0.6f, 0.95f);
  const Rgb b = drawHsv(rng, 0, 360, 0.1f, 0.6f, 0.3f, 0.8f);
  const bool checker = rng.chance(0.5);
  const float grout_v = rng.uniform(0.15f, 0.35f);
  const Rgb grout = hsv(rng.uniform(0, 360), 0.1f, grout_v);
  Fbm speck(rng, 16, 3);
  std::vector<float> jitter(static_cast<size_t>(count * count));
  for (float& j : jitter) j = rng.uniform(0.85f, 1.15f);
  cv::Mat img(n, n, CV_8UC3);
  const float cell = static_cast<float>(n) / count;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const int cx = std::min(count - 1, static_cast<int>(x / cell)), cy = std::min(count - 1, static_cast<int>(y / cell));
      const float fx = x / cell - cx, fy = y / cell - cy;
      const Rgb& c = (checker && (cx + cy) % 2) ? b : a;
      const float s = speck.at((x + 0.5f) / n, (y + 0.5f) / n);
      Rgb out = scale(c, jitter[static_cast<size_t>(cy * count + cx)] * (0.8f + 0.4f * s));
      if (fx < 0.05f || fy < 0.05f || fx > 0.95f || fy > 0.95f) out = grout;
      put(img, y, x, out);
    }
  }
  return img;
}

cv::Mat carpet(SeededRng& rng, int n) {
  const Rgb a = drawHsv(rng, 0, 360, 0.3f, 0.7f, 0.35f, 0.7f);
  const Rgb b = drawHsv(rng, 0, 360, 0.2f, 0.6f, 0.15f, 0.5f);
  const int reps = rng.range(3, 6);
  const int style = rng.range(0, 2);
  Noise pile(rng, 128);
  Fbm wear(rng, 4, 3);
  cv::Mat img(n, n, CV_8UC3);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const float u = (x + 0.5f) / n * reps, v = (y + 0.5f) / n * reps;
      const float fu = u - std::floor(u), fv = v - std::floor(v);
      bool on = false;
      if (style == 0) on = std::fabs(fu - 0.5f) + std::fabs(fv - 0.5f) < 0.3f;            // diamonds
      else if (style == 1) on = (fu < 0.2f) != (fv < 0.2f);                             // grid lines
      else on = ((static_cast<int>(u * 2) + static_cast<int>(v * 2)) % 2) == 0;          // checks
      const float p = pile.at((x + 0.5f) / n, (y + 0.5f) / n);
      const float w = wear.at((x + 0.5f) / n, (y + 0.5f) / n);
      put(img, y, x, scale(on ? b : a, 0.7f + 0.5f * p * w + 0.1f));
    }
  }
  return img;
}

cv::Mat plaster(SeededRng& rng, int n) {
  const Rgb base = drawHsv(rng, 0, 360, 0.05f, 0.3f, 0.7f, 0.92f);
  const Rgb spot = drawHsv(rng, 0, 360, 0.1f, 0.4f, 0.35f, 0.6f);
  Fbm mottle(rng, 4, 5);
  Noise fine(rng, 64);
  const int panels = rng.range(2, 3);
  cv::Mat img(n, n, CV_8UC3);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const float u = (x + 0.5f) / n, v = (y + 0.5f) / n;
      const float m = mottle.at(u, v);
      const float f = fine.at(u, v);
      // Blotches of a second colour give the plaster corners to match.
      const float t = std::clamp((m - 0.55f) * 6.0f, 0.0f, 1.0f);
      Rgb c = mix(base, spot, t);
      c = scale(c, 0.85f + 0.3f * f);
      const float pu = u * panels - std::floor(u * panels), pv = v * panels - std::floor(v * panels);
      if (pu < 0.015f || pv < 0.015f) c = scale(c, 0.55f);  // panel seams
      put(img, y, x, c);
    }
  }
  return img;
}

cv::Mat wallpaper(SeededRng& rng, int n) {
  const Rgb bg = drawHsv(rng, 0, 360, 0.1f, 0.5f, 0.6f, 0.95f);
  const Rgb stripe = drawHsv(rng, 0, 360, 0.2f, 0.6f, 0.4f, 0.8f);
  const Rgb ink = drawHsv(rng, 0, 360, 0.4f, 0.9f, 0.15f, 0.55f);
  const int stripes = rng.range(3, 6);
  const float stripe_w = rng.uniform(0.15f, 0.35f);
  cv::Mat img(n, n, CV_8UC3);
  Noise paper(rng, 64);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const float u = (x + 0.5f) / n * stripes;
      const bool s = (u - std::floor(u)) < stripe_w;
      put(img, y, x, scale(s ? stripe : bg, 0.9f + 0.2f * paper.at((x + 0.5f) / n, (y + 0.5f) / n)));
    }
  }
  // Motifs on a lattice that divides the tile, so it stays seamless.
  const int motifs = rng.range(3, 5);
  const int shape = rng.range(0, 2);
  const float cell = static_cast<float>(n) / motifs;
  const int r = static_cast<int>(cell * rng.uniform(0.18f, 0.3f));
  for (int j = 0; j < motifs; ++j) {
    for (int i = 0; i < motifs; ++i) {
      const cv::Point c(static_cast<int>((i + 0.5f + 0.5f * (j % 2)) * cell) % n, static_cast<int>((j + 0.5f) * cell));
      if (shape == 0) {
        cv::circle(img, c, r, scalar(ink), -1, cv::LINE_8);
        cv::circle(img, c, r / 2, scalar(bg), -1, cv::LINE_8);
      } else if (shape == 1) {
        std::vector<cv::Point> d = {{c.x, c.y - r}, {c.x + r, c.y}, {c.x, c.y + r}, {c.x - r, c.y}};
        cv::fillConvexPoly(img, d, scalar(ink), cv::LINE_8);
      } else {
        cv::rectangle(img, {c.x - r, c.y - r / 3}, {c.x + r, c.y + r / 3}, scalar(ink), -1);
        cv::rectangle(img, {c.x - r / 3, c.y - r}, {c.x + r / 3, c.y + r}, scalar(ink), -1);
      }
    }
  }
  return img;
}

cv::Mat fabric(SeededRng& rng, int n) {
  const Rgb a = drawHsv(rng, 0, 360, 0.3f, 0.8f, 0.35f, 0.8f);
  const Rgb b = drawHsv(rng, 0, 360, 0.2f, 0.7f, 0.2f, 0.6f);
  const int checks = rng.range(2, 4);
  const int weave = 64;
  const float line_v = rng.chance(0.5) ? rng.uniform(0.8f, 1.0f) : rng.uniform(0.05f, 0.2f);  // light or dark
  const float line_s = rng.uniform(0.3f, 0.9f);
  const Rgb line = hsv(rng.uniform(0, 360), line_s, line_v);
  Noise slub(rng, 32);
  cv::Mat img(n, n, CV_8UC3);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const float u = (x + 0.5f) / n, v = (y + 0.5f) / n;
      const bool cu = static_cast<int>(u * checks * 2) % 2 == 0, cv_ = static_cast<int>(v * checks * 2) % 2 == 0;
      Rgb c = cu && cv_ ? b : (cu || cv_ ? mix(a, b, 0.45f) : a);
      const int wx = static_cast<int>(u * weave), wy = static_cast<int>(v * weave);
      const float thread = ((wx + wy) % 2 == 0) ? 1.1f : 0.8f;
      c = scale(c, thread * (0.85f + 0.3f * slub.at(u, v)));
      // Thin plaid lines of a third colour: crossings give strong corners.
      const float pu = u * checks * 2 - std::floor(u * checks * 2), pv = v * checks * 2 - std::floor(v * checks * 2);
      if (std::fabs(pu - 0.5f) < 0.06f || std::fabs(pv - 0.5f) < 0.06f) c = line;
      put(img, y, x, c);
    }
  }
  return img;
}

cv::Mat foliage(SeededRng& rng, int n) {
  const float hue = rng.uniform(85, 140);
  cv::Mat img(n, n, CV_8UC3, scalar(hsv(hue, 0.7f, 0.2f)));
  // Overlapping leaf ellipses, drawn 3x3 times shifted so the tile wraps.
  const int leaves = 90;
  for (int i = 0; i < leaves; ++i) {
    const cv::Point c = drawPoint(rng, 0, n - 1, 0, n - 1);
    const int minor = rng.range(n / 80 + 2, n / 30 + 2);
    const cv::Size ax(rng.range(n / 30, n / 12), minor);
    const double ang = rng.uniform(0, 180);
    const float v = rng.uniform(0.3f, 0.8f);
    const float s = rng.uniform(0.5f, 0.9f);
    const cv::Scalar col = scalar(hsv(hue + rng.uniform(-20, 20), s, v));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        cv::ellipse(img, c + cv::Point(dx * n, dy * n), ax, ang, 0, 360, col, -1, cv::LINE_8);
      }
    }
  }
  return img;
}

cv::Mat painting(SeededRng& rng, int n, bool poster) {
  const float hue = rng.uniform(0, 360);
  Fbm sky(rng, 2, 4);
  cv::Mat img(n, n, CV_8UC3);
  const float top_v = rng.uniform(0.5f, 1.0f);
  const Rgb top = hsv(hue, rng.uniform(0.2f, 0.8f), top_v);
  const float bottom_v = rng.uniform(0.2f, 0.8f);
  const float bottom_s = rng.uniform(0.2f, 0.8f);
  const Rgb bottom = hsv(hue + rng.uniform(60, 200), bottom_s, bottom_v);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const float t = std::clamp((y + 0.5f) / n + (sky.at((x + 0.5f) / n, (y + 0.5f) / n) - 0.5f) * 0.6f, 0.0f, 1.0f);
      put(img, y, x, mix(top, bottom, t));
    }
  }
  const int shapes = poster ? rng.range(4, 8) : rng.range(10, 22);
  for (int i = 0; i < shapes; ++i) {
    const cv::Scalar col = scalar(drawHsv(rng, 0, 360, 0.3f, 1.0f, 0.1f, 1.0f));
    const cv::Point c = drawPoint(rng, 0, n - 1, 0, n - 1);
    const int r = rng.range(n / 20, n / 5);
    switch (rng.range(0, 3)) {
      case 0: cv::circle(img, c, r, col, -1, cv::LINE_8); break;
      case 1: cv::rectangle(img, c, c + drawPoint(rng, -r * 2, r * 2, -r * 2, r * 2), col, -1); break;
      case 2: {
        const int thickness = rng.range(2, 8);
        cv::line(img, c, drawPoint(rng, 0, n - 1, 0, n - 1), col, thickness, cv::LINE_8);
        break;
      }
      default: {
        std::vector<cv::Point> tri = {c, c + cv::Point(rng.range(-r, r), r), c + cv::Point(r, rng.range(-r, r))};
        cv::fillConvexPoly(img, tri, col, cv::LINE_8);
      }
    }
  }
  if (poster) {
    // Bars of fake text: strong, repeatable edges.
    const cv::Scalar ink = scalar(hsv(hue + 180, 0.2f, rng.chance(0.5) ? 0.05f : 0.95f));
    const int lines = rng.range(3, 6);
    for (int l = 0; l < lines; ++l) {
      const int y = n * 6 / 10 + l * n / 16;
      int x = n / 10;
      while (x < n * 9 / 10) {
        const int w = rng.range(n / 40, n / 10);
        cv::rectangle(img, {x, y}, {std::min(x + w, n * 9 / 10), y + n / 28}, ink, -1);
        x += w + n / 50;
      }
    }
  }
  return img;
}

cv::Mat window(SeededRng& rng, int n) {
  Fbm clouds(rng, 4, 4);
  const Rgb sky = drawHsv(rng, 195, 220, 0.3f, 0.6f, 0.8f, 1.0f);
  const Rgb grass = drawHsv(rng, 70, 130, 0.4f, 0.8f, 0.3f, 0.6f);
  const int horizon = n * rng.range(50, 70) / 100;
  cv::Mat img(n, n, CV_8UC3);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const float c = clouds.at((x + 0.5f) / n, (y + 0.5f) / n);
      put(img, y, x, y < horizon ? mix(sky, Rgb{250, 250, 250}, std::clamp((c - 0.5f) * 3.0f, 0.0f, 1.0f))
                                 : scale(grass, 0.7f + 0.6f * c));
    }
  }
  // Houses and trees on the horizon.
  for (int i = 0; i < rng.range(3, 7); ++i) {
    const int x = rng.range(0, n - 1), w = rng.range(n / 12, n / 5), h = rng.range(n / 10, n / 4);
    const float wall_v = rng.uniform(0.4f, 0.9f);
    cv::rectangle(img, {x, horizon - h}, {x + w, horizon}, scalar(hsv(rng.uniform(0, 60), 0.4f, wall_v)), -1);
    std::vector<cv::Point> roof = {{x - w / 8, horizon - h}, {x + w + w / 8, horizon - h}, {x + w / 2, horizon - h - h / 2}};
    cv::fillConvexPoly(img, roof, scalar(hsv(rng.uniform(0, 30), 0.6f, 0.35f)), cv::LINE_8);
    cv::rectangle(img, {x + w / 4, horizon - h * 2 / 3}, {x + w / 2, horizon - h / 3}, cv::Scalar(40, 50, 70), -1);
  }
  for (int i = 0; i < rng.range(2, 5); ++i) {
    const int height = rng.range(n / 20, n / 8);
    const cv::Point c(rng.range(0, n - 1), horizon - height);
    const cv::Scalar leaves = scalar(hsv(rng.uniform(90, 140), 0.7f, 0.35f));
    cv::circle(img, c, rng.range(n / 20, n / 10), leaves, -1);
  }
  // Mullions: the window frame's cross.
  cv::rectangle(img, {n / 2 - n / 50, 0}, {n / 2 + n / 50, n - 1}, cv::Scalar(235, 235, 230), -1);
  cv::rectangle(img, {0, n / 2 - n / 50}, {n - 1, n / 2 + n / 50}, cv::Scalar(235, 235, 230), -1);
  return img;
}

}  // namespace

std::string textureKindName(TextureKind kind) {
  switch (kind) {
    case TextureKind::Wood: return "wood";
    case TextureKind::Tiles: return "tiles";
    case TextureKind::Carpet: return "carpet";
    case TextureKind::Plaster: return "plaster";
    case TextureKind::Wallpaper: return "wallpaper";
    case TextureKind::Fabric: return "fabric";
    case TextureKind::Foliage: return "foliage";
    case TextureKind::Painting: return "painting";
    case TextureKind::Poster: return "poster";
    case TextureKind::Window: return "window";
  }
  return "unknown";
}

cv::Mat makeTexture(TextureKind kind, uint64_t seed, int size) {
  if (size < 16 || size > 4096) fail("texture size {} out of range [16, 4096]", size);
  SeededRng rng(seed);
  switch (kind) {
    case TextureKind::Wood: return wood(rng, size);
    case TextureKind::Tiles: return tiles(rng, size);
    case TextureKind::Carpet: return carpet(rng, size);
    case TextureKind::Plaster: return plaster(rng, size);
    case TextureKind::Wallpaper: return wallpaper(rng, size);
    case TextureKind::Fabric: return fabric(rng, size);
    case TextureKind::Foliage: return foliage(rng, size);
    case TextureKind::Painting: return painting(rng, size, false);
    case TextureKind::Poster: return painting(rng, size, true);
    case TextureKind::Window: return window(rng, size);
  }
  fail("unknown texture kind {}", static_cast<int>(kind));
}

}  // namespace navbench::scenes
