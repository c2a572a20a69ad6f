#include "procedural_texture.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "asset_rng.h"

namespace nbv::sim::tools {
namespace {

// Value noise: uniform values on a grid of spacing (wx, wy) px, cubic-interpolated to `size`.
cv::Mat ValueNoise(AssetRng& rng, cv::Size size, double wx, double wy) {
  const int gw = static_cast<int>(std::ceil(size.width / wx)) + 3;
  const int gh = static_cast<int>(std::ceil(size.height / wy)) + 3;
  cv::Mat grid(gh, gw, CV_32F);
  for (int r = 0; r < gh; ++r) {
    for (int c = 0; c < gw; ++c) grid.at<float>(r, c) = static_cast<float>(rng.Real(0, 1));
  }
  cv::Mat big;
  cv::resize(grid, big, cv::Size(static_cast<int>(gw * wx), static_cast<int>(gh * wy)), 0, 0,
             cv::INTER_CUBIC);
  const int ox = static_cast<int>(wx), oy = static_cast<int>(wy);  // skip the border cells
  return big(cv::Rect(ox, oy, size.width, size.height)).clone();
}

// Fractal (multi-octave) value noise from `wavelength` down to 8 px, stretched by
// `aspect` along y, normalised to [0, 1].
cv::Mat Fbm(AssetRng& rng, cv::Size size, double wavelength, double persistence = 0.6,
            double aspect = 1.0) {
  cv::Mat sum = cv::Mat::zeros(size, CV_32F);
  double amplitude = 1.0;
  for (double w = wavelength; w >= 8.0; w /= 2, amplitude *= persistence) {
    sum += amplitude * ValueNoise(rng, size, w, w * aspect);
  }
  cv::normalize(sum, sum, 0, 1, cv::NORM_MINMAX);
  return sum;
}

cv::Vec3f Mix(const cv::Vec3f& a, const cv::Vec3f& b, float t) { return a + (b - a) * t; }

// t in [0, 1] through dark -> mid -> light.
cv::Mat ColourMap(const cv::Mat& t, const Palette& p) {
  cv::Mat out(t.size(), CV_32FC3);
  for (int r = 0; r < t.rows; ++r) {
    for (int c = 0; c < t.cols; ++c) {
      const float v = std::clamp(t.at<float>(r, c), 0.0f, 1.0f);
      out.at<cv::Vec3f>(r, c) = v < 0.5f ? Mix(p.dark, p.mid, 2 * v) : Mix(p.mid, p.light, 2 * v - 1);
    }
  }
  return out;
}

cv::Scalar Bgr(const cv::Vec3f& v) { return cv::Scalar(v[0], v[1], v[2]); }

// A colour between two palette entries with a random tint.
cv::Vec3f Pick(AssetRng& rng, const cv::Vec3f& a, const cv::Vec3f& b) {
  cv::Vec3f c = Mix(a, b, static_cast<float>(rng.Real(0, 1)));
  for (int k = 0; k < 3; ++k) c[k] = std::clamp(c[k] * static_cast<float>(rng.Real(0.8, 1.2)), 0.0f, 1.0f);
  return c;
}

int Count(int per_reference_area, cv::Size size) {
  return per_reference_area * size.width * size.height / (384 * 512);
}

cv::Mat Pebbles(AssetRng& rng, cv::Size size, const Palette& p) {
  cv::Mat image = ColourMap(0.35 * Fbm(rng, size, 64), p);
  const int radii[] = {90, 60, 40, 26, 16};
  const int counts[] = {10, 25, 60, 120, 200};
  for (int layer = 0; layer < 5; ++layer) {
    for (int i = 0; i < Count(counts[layer], size); ++i) {
      const cv::Point c(rng.Int(0, size.width - 1), rng.Int(0, size.height - 1));
      const int a = std::max(4, rng.Int(radii[layer] / 2, radii[layer]));
      const int b = std::max(3, static_cast<int>(a * rng.Real(0.55, 1.0)));
      const double angle = rng.Real(0, 180);
      const cv::Vec3f colour = Pick(rng, p.dark, p.light);
      // A dark rim, the stone, and a highlight up and to the left: lit from the top left.
      cv::ellipse(image, c, cv::Size(a + 2, b + 2), angle, 0, 360, Bgr(p.dark * 0.5f), cv::FILLED, cv::LINE_AA);
      cv::ellipse(image, c, cv::Size(a, b), angle, 0, 360, Bgr(colour), cv::FILLED, cv::LINE_AA);
      cv::ellipse(image, c - cv::Point(a / 4, b / 4), cv::Size(a / 2, b / 2), angle, 0, 360,
                  Bgr(Mix(colour, p.light, 0.35f)), cv::FILLED, cv::LINE_AA);
    }
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.5);
  return image;
}

cv::Mat Terrazzo(AssetRng& rng, cv::Size size, const Palette& p) {
  cv::Mat image = ColourMap(0.4 + 0.45 * Fbm(rng, size, 128), p);
  const int radii[] = {48, 30, 18, 10};
  const int counts[] = {40, 120, 300, 500};
  for (int layer = 0; layer < 4; ++layer) {
    for (int i = 0; i < Count(counts[layer], size); ++i) {
      const cv::Point c(rng.Int(0, size.width - 1), rng.Int(0, size.height - 1));
      const int r = std::max(3, rng.Int(radii[layer] / 2, radii[layer]));
      std::vector<cv::Point> chip;
      const int n = rng.Int(4, 7);
      for (int k = 0; k < n; ++k) {
        const double a = 2 * std::numbers::pi * (k + rng.Real(0, 0.6)) / n;
        const double d = r * rng.Real(0.5, 1.0);
        chip.emplace_back(c.x + static_cast<int>(d * std::cos(a)), c.y + static_cast<int>(d * std::sin(a)));
      }
      const cv::Vec3f colour = rng.Int(0, 2) == 0 ? Pick(rng, p.dark, p.mid) : Pick(rng, p.mid * 0.3f, p.light);
      cv::fillPoly(image, std::vector<std::vector<cv::Point>>{chip}, Bgr(colour), cv::LINE_AA);
    }
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  return image;
}

cv::Mat Bark(AssetRng& rng, cv::Size size, const Palette& p) {
  const cv::Mat warp = Fbm(rng, size, 96, 0.6, 3.0);
  const cv::Mat grain = Fbm(rng, size, 32, 0.7, 4.0);
  const double period = rng.Real(28, 44);
  cv::Mat t(size, CV_32F);
  for (int r = 0; r < size.height; ++r) {
    for (int c = 0; c < size.width; ++c) {
      const double s = std::sin(2 * std::numbers::pi * c / period + 7.0 * warp.at<float>(r, c));
      t.at<float>(r, c) = static_cast<float>(0.15 + 0.55 * (0.5 + 0.5 * s) + 0.3 * grain.at<float>(r, c));
    }
  }
  cv::Mat image = ColourMap(t, p);
  // Cracks: dark where the stripe is at its trough and the grain is low.
  for (int r = 0; r < size.height; ++r) {
    for (int c = 0; c < size.width; ++c) {
      if (t.at<float>(r, c) < 0.28f) image.at<cv::Vec3f>(r, c) = p.dark * 0.3f;
    }
  }
  // Lenticels: short dark dashes across the grain, as on birch bark.
  for (int i = 0; i < Count(260, size); ++i) {
    const cv::Point c(rng.Int(0, size.width - 1), rng.Int(0, size.height - 1));
    const int half = rng.Int(5, 16), thick = rng.Int(3, 7);
    cv::ellipse(image, c, cv::Size(half, thick / 2 + 1), rng.Real(-10, 10), 0, 360,
                Bgr(Pick(rng, p.dark * 0.3f, p.dark)), cv::FILLED, cv::LINE_AA);
  }
  // Knots: dark rings round a lighter core.
  for (int i = 0; i < Count(16, size); ++i) {
    const cv::Point c(rng.Int(0, size.width - 1), rng.Int(0, size.height - 1));
    const int a = rng.Int(8, 22), b = static_cast<int>(a * rng.Real(1.2, 2.0));
    cv::ellipse(image, c, cv::Size(a, b), 0, 0, 360, Bgr(p.dark * 0.4f), cv::FILLED, cv::LINE_AA);
    cv::ellipse(image, c, cv::Size(a * 2 / 3, b * 2 / 3), 0, 0, 360, Bgr(p.mid), cv::FILLED, cv::LINE_AA);
    cv::ellipse(image, c, cv::Size(a / 3, b / 3), 0, 0, 360, Bgr(p.dark * 0.6f), cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  return image;
}

cv::Mat Lichen(AssetRng& rng, cv::Size size, const Palette& p) {
  cv::Mat image = ColourMap(0.3 + 0.4 * Fbm(rng, size, 128), p);
  // Three generations of patches at decreasing scales, each rimmed in dark.
  const double wavelengths[] = {96, 48, 24};
  const double thresholds[] = {0.62, 0.66, 0.70};
  for (int g = 0; g < 3; ++g) {
    const cv::Mat n = Fbm(rng, size, wavelengths[g], 0.5);
    const cv::Mat patch = n > thresholds[g];
    cv::Mat rim;
    cv::dilate(patch, rim, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7)));
    const cv::Vec3f colour = g == 1 ? Pick(rng, p.dark, p.mid) : Pick(rng, p.mid, p.light);
    image.setTo(Bgr(p.dark * 0.4f), rim);
    cv::Mat tinted = ColourMap(0.5 + 0.5 * n, {colour * 0.7f, colour, Mix(colour, p.light, 0.6f)});
    tinted.copyTo(image, patch);
  }
  // Fruiting bodies: small round spots, dark and light.
  for (int i = 0; i < Count(350, size); ++i) {
    const cv::Point c(rng.Int(0, size.width - 1), rng.Int(0, size.height - 1));
    cv::circle(image, c, rng.Int(3, 9), Bgr(rng.Int(0, 1) ? Pick(rng, p.dark * 0.3f, p.dark) : p.light),
               cv::FILLED, cv::LINE_AA);
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.2);
  return image;
}

cv::Mat Marble(AssetRng& rng, cv::Size size, const Palette& p) {
  const cv::Mat warp = Fbm(rng, size, 192, 0.55);
  const cv::Mat cloud = Fbm(rng, size, 96, 0.6);
  const double angle = rng.Real(0, std::numbers::pi), period = rng.Real(90, 140);
  const double dx = std::cos(angle), dy = std::sin(angle);
  cv::Mat image(size, CV_32FC3);
  for (int r = 0; r < size.height; ++r) {
    for (int c = 0; c < size.width; ++c) {
      const double s = std::sin(2 * std::numbers::pi * (c * dx + r * dy) / period +
                                9.0 * warp.at<float>(r, c));
      const float vein = static_cast<float>(std::pow(1.0 - std::abs(s), 6.0));
      const cv::Vec3f ground = Mix(p.mid, p.light, 0.3f + 0.7f * cloud.at<float>(r, c));
      image.at<cv::Vec3f>(r, c) = Mix(ground, p.dark, vein);
    }
  }
  // Speckles of mineral: small dark and light flecks.
  for (int i = 0; i < Count(420, size); ++i) {
    const cv::Point c(rng.Int(0, size.width - 1), rng.Int(0, size.height - 1));
    const int r = rng.Int(3, 10);
    cv::circle(image, c, r, Bgr(rng.Int(0, 1) ? Pick(rng, p.dark, p.mid) : p.light), cv::FILLED,
               cv::LINE_AA);
  }
  cv::GaussianBlur(image, image, cv::Size(0, 0), 1.0);
  return image;
}

}  // namespace

cv::Mat ProceduralTexture(std::uint64_t seed, cv::Size size, TextureStyle style,
                          const Palette& palette) {
  AssetRng rng(seed);
  cv::Mat image;
  switch (style) {
    case TextureStyle::kPebbles: image = Pebbles(rng, size, palette); break;
    case TextureStyle::kTerrazzo: image = Terrazzo(rng, size, palette); break;
    case TextureStyle::kBark: image = Bark(rng, size, palette); break;
    case TextureStyle::kLichen: image = Lichen(rng, size, palette); break;
    case TextureStyle::kMarble: image = Marble(rng, size, palette); break;
  }
  // Uneven light, as in a photograph: a gradient across the face and slow blotches.
  const double gx = rng.Real(-0.25, 0.25), gy = rng.Real(-0.25, 0.25);
  const cv::Mat blotch = Fbm(rng, size, 256, 0.5);
  for (int r = 0; r < size.height; ++r) {
    for (int c = 0; c < size.width; ++c) {
      const double light = 0.9 + gx * (2.0 * c / size.width - 1) + gy * (2.0 * r / size.height - 1) +
                           0.2 * (blotch.at<float>(r, c) - 0.5);
      image.at<cv::Vec3f>(r, c) *= static_cast<float>(light);
    }
  }
  // Fine grain (sensor-like), then 8 bits.
  const cv::Mat grain = ValueNoise(rng, size, 2, 2);
  cv::Mat out(size, CV_8UC3);
  for (int r = 0; r < size.height; ++r) {
    for (int c = 0; c < size.width; ++c) {
      const float g = 0.06f * (grain.at<float>(r, c) - 0.5f);
      const cv::Vec3f v = image.at<cv::Vec3f>(r, c);
      for (int k = 0; k < 3; ++k) {
        out.at<cv::Vec3b>(r, c)[k] = cv::saturate_cast<uchar>(std::lround(255.0f * std::clamp(v[k] + g, 0.0f, 1.0f)));
      }
    }
  }
  return out;
}

}  // namespace nbv::sim::tools
