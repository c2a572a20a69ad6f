#include "collage_texture.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "asset_rng.h"

namespace nbv::sim::tools {
namespace {

cv::Scalar Colour(AssetRng& rng) {
  // Saturated, high-contrast colours: each channel near 0 or near 255.
  const int c[3] = {rng.Int(0, 1) * 200 + rng.Int(0, 55), rng.Int(0, 1) * 200 + rng.Int(0, 55),
                    rng.Int(0, 1) * 200 + rng.Int(0, 55)};
  return cv::Scalar(c[0], c[1], c[2]);
}

}  // namespace

cv::Mat CollageTexture(std::uint64_t seed, int width, int height, const std::string& caption) {
  AssetRng rng(seed);
  cv::Mat image(height, width, CV_8UC3, Colour(rng));
  const int fonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX,
                       cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_TRIPLEX};
  // Large to small so that small detail stays on top. Seen from 1 m at 320x240 a texture
  // pixel is about 0.2 image pixels, so detail is kept at 16 texture px and above.
  const int scales[] = {160, 100, 64, 40, 24, 16};
  const int counts[] = {12, 30, 70, 160, 300, 300};
  for (int layer = 0; layer < 6; ++layer) {
    const int scale = scales[layer];
    const int count = counts[layer] * width * height / (384 * 512);
    for (int i = 0; i < count; ++i) {
      const cv::Point c(rng.Int(0, width - 1), rng.Int(0, height - 1));
      const int r = std::max(3, rng.Int(scale / 2, scale));
      const cv::Scalar colour = Colour(rng);
      switch (rng.Int(0, 4)) {
        case 0:
          cv::circle(image, c, r / 2, colour, cv::FILLED, cv::LINE_AA);
          break;
        case 1:
          cv::rectangle(image, c, c + cv::Point(rng.Int(r / 3, r), rng.Int(r / 3, r)), colour,
                        cv::FILLED, cv::LINE_AA);
          break;
        case 2: {
          std::vector<cv::Point> poly;
          const int n = rng.Int(3, 6);
          for (int k = 0; k < n; ++k) {
            poly.emplace_back(c.x + rng.Int(-r, r), c.y + rng.Int(-r, r));
          }
          cv::fillConvexPoly(image, poly, colour, cv::LINE_AA);
          break;
        }
        case 3: {
          const char letters[] = "ABCDEFGHJKLMNPQRSTUVWXYZ0123456789#&%@";
          std::string text;
          const int n = rng.Int(1, 4);
          for (int k = 0; k < n; ++k) text += letters[rng.Int(0, sizeof(letters) - 2)];
          const double font_scale = std::max(0.3, r / 30.0);
          cv::putText(image, text, c, fonts[rng.Int(0, 3)], font_scale, colour,
                      std::max(1, r / 12), cv::LINE_AA);
          break;
        }
        default:
          cv::line(image, c, c + cv::Point(rng.Int(-2 * r, 2 * r), rng.Int(-2 * r, 2 * r)),
                   colour, std::max(1, r / 8), cv::LINE_AA);
          break;
      }
    }
  }
  if (!caption.empty()) {
    // A big numeral with a contrasting outline: the distinguishing face's signature.
    const double font_scale = width / 90.0;
    const int thickness = width / 30;
    int base = 0;
    const cv::Size text = cv::getTextSize(caption, cv::FONT_HERSHEY_DUPLEX, font_scale,
                                          thickness, &base);
    const cv::Point origin((width - text.width) / 2, (height + text.height) / 2);
    cv::putText(image, caption, origin, cv::FONT_HERSHEY_DUPLEX, font_scale,
                cv::Scalar(255, 255, 255), thickness + 12, cv::LINE_AA);
    cv::putText(image, caption, origin, cv::FONT_HERSHEY_DUPLEX, font_scale,
                cv::Scalar(0, 0, 0), thickness, cv::LINE_AA);
  }
  return image;
}

}  // namespace nbv::sim::tools
