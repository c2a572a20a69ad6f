#include "nbv/core/stereo_feature_extractor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "nbv/core/check.h"

namespace nbv {
namespace {

[[noreturn]] void BadOption(const std::string& field, double value, const std::string& allowed) {
  std::ostringstream os;
  os << "StereoFeatureOptions." << field << " = " << value << " is invalid: " << allowed;
  throw std::invalid_argument(os.str());
}

std::string Describe(const cv::Mat& image) {
  std::ostringstream os;
  os << image.cols << "x" << image.rows << " with " << image.channels() << " channel(s) of depth "
     << image.depth();
  return os.str();
}

cv::Mat ToGrey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// Normalised cross-correlation of two equally sized CV_32F patches.
double Ncc(const cv::Mat& a, const cv::Mat& b) {
  const cv::Scalar mean_a = cv::mean(a), mean_b = cv::mean(b);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (int r = 0; r < a.rows; ++r) {
    const float* pa = a.ptr<float>(r);
    const float* pb = b.ptr<float>(r);
    for (int c = 0; c < a.cols; ++c) {
      const double da = pa[c] - mean_a[0], db = pb[c] - mean_b[0];
      sab += da * db;
      saa += da * da;
      sbb += db * db;
    }
  }
  if (saa <= 1e-9 || sbb <= 1e-9) return -1.0;
  return sab / std::sqrt(saa * sbb);
}

float L2(const float* a, const float* b, int n) {
  float sum = 0.0f;
  for (int k = 0; k < n; ++k) {
    const float d = a[k] - b[k];
    sum += d * d;
  }
  return std::sqrt(sum);
}

// Candidate right keypoint j for a left keypoint, with its descriptor distance.
struct Candidate {
  int right = -1;
  float distance = 0.0f;
};

}  // namespace

void StereoFeatureOptions::Validate() const {
  if (sift_max_features < 0) BadOption("sift_max_features", sift_max_features, "must be >= 0 (0 = all)");
  if (sift_octave_layers < 1) BadOption("sift_octave_layers", sift_octave_layers, "must be >= 1");
  if (!(sift_contrast_threshold > 0)) BadOption("sift_contrast_threshold", sift_contrast_threshold, "must be > 0");
  if (!(sift_edge_threshold > 0)) BadOption("sift_edge_threshold", sift_edge_threshold, "must be > 0");
  if (!(sift_sigma > 0)) BadOption("sift_sigma", sift_sigma, "must be > 0");
  if (!(row_tolerance_px >= 0) || !std::isfinite(row_tolerance_px))
    BadOption("row_tolerance_px", row_tolerance_px, "must be finite and >= 0");
  if (!(min_disparity_px > 0) || !std::isfinite(min_disparity_px))
    BadOption("min_disparity_px", min_disparity_px, "must be finite and > 0 (finite depth)");
  if (!(max_disparity_px > min_disparity_px) || !std::isfinite(max_disparity_px))
    BadOption("max_disparity_px", max_disparity_px, "must be finite and > min_disparity_px");
  if (!(ratio > 0 && ratio <= 1)) BadOption("ratio", ratio, "must be in (0, 1]");
  if (!(max_descriptor_distance > 0)) BadOption("max_descriptor_distance", max_descriptor_distance, "must be > 0");
  if (!(max_scale_ratio >= 1)) BadOption("max_scale_ratio", max_scale_ratio, "must be >= 1");
  if (correlation_half_window_px < 1)
    BadOption("correlation_half_window_px", correlation_half_window_px, "must be >= 1");
  if (correlation_search_px < 1) BadOption("correlation_search_px", correlation_search_px, "must be >= 1");
  if (!(min_correlation >= -1 && min_correlation <= 1))
    BadOption("min_correlation", min_correlation, "must be in [-1, 1]");
  if (!(pixel_sigma_px > 0) || !std::isfinite(pixel_sigma_px))
    BadOption("pixel_sigma_px", pixel_sigma_px, "must be finite and > 0");
  if (!(disparity_sigma_px > 0) || !std::isfinite(disparity_sigma_px))
    BadOption("disparity_sigma_px", disparity_sigma_px, "must be finite and > 0");
}

StereoFeatureExtractor::StereoFeatureExtractor(const StereoFeatureOptions& options)
    : options_(options) {
  options_.Validate();
}

StereoMatches StereoFeatureExtractor::Match(const cv::Mat& left, const cv::Mat& right) const {
  auto valid_type = [](const cv::Mat& m) {
    return !m.empty() && m.depth() == CV_8U && (m.channels() == 1 || m.channels() == 3);
  };
  if (!valid_type(left) || !valid_type(right) || left.size() != right.size() ||
      left.channels() != right.channels()) {
    throw std::invalid_argument(
        "stereo pair: left image is " + Describe(left) + ", right image is " + Describe(right) +
        "; both must be non-empty 8-bit grey or BGR images of the same size");
  }
  const cv::Mat grey_left = ToGrey(left), grey_right = ToGrey(right);
  const cv::Ptr<cv::SIFT> sift =
      cv::SIFT::create(options_.sift_max_features, options_.sift_octave_layers,
                       options_.sift_contrast_threshold, options_.sift_edge_threshold,
                       options_.sift_sigma);
  std::vector<cv::KeyPoint> kp_left, kp_right;
  cv::Mat desc_left, desc_right;
  // Left and right as two parallel tasks when OpenCV has threads (each then runs SIFT
  // serially inside: nested parallel_for_ is serial); the results do not depend on it.
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& range) {
    for (int side = range.start; side < range.end; ++side) {
      if (side == 0) {
        sift->detectAndCompute(grey_left, cv::noArray(), kp_left, desc_left);
      } else {
        sift->detectAndCompute(grey_right, cv::noArray(), kp_right, desc_right);
      }
    }
  });

  StereoMatches out;
  out.left_keypoints = static_cast<int>(kp_left.size());
  out.right_keypoints = static_cast<int>(kp_right.size());
  out.descriptors = cv::Mat(0, 128, CV_32F);
  if (kp_left.empty() || kp_right.empty()) return out;
  NBV_DEMAND(desc_left.type() == CV_32F && desc_right.type() == CV_32F,
             "SIFT descriptors are expected to be CV_32F");

  // Right keypoints sorted by row, to find those within the row tolerance quickly.
  std::vector<int> right_by_row(kp_right.size());
  for (size_t j = 0; j < kp_right.size(); ++j) right_by_row[j] = static_cast<int>(j);
  std::stable_sort(right_by_row.begin(), right_by_row.end(),
                   [&](int a, int b) { return kp_right[a].pt.y < kp_right[b].pt.y; });
  std::vector<float> right_rows(right_by_row.size());
  for (size_t k = 0; k < right_by_row.size(); ++k) right_rows[k] = kp_right[right_by_row[k]].pt.y;

  const int n_left = static_cast<int>(kp_left.size());
  std::vector<std::vector<Candidate>> candidates(n_left);
  // For the left-right check: the best left keypoint of each right keypoint.
  std::vector<int> best_left_of_right(kp_right.size(), -1);
  std::vector<float> best_left_distance(kp_right.size(), std::numeric_limits<float>::max());
  const float tol = static_cast<float>(options_.row_tolerance_px);
  for (int i = 0; i < n_left; ++i) {
    const cv::KeyPoint& a = kp_left[i];
    const auto lo = std::lower_bound(right_rows.begin(), right_rows.end(), a.pt.y - tol);
    const auto hi = std::upper_bound(right_rows.begin(), right_rows.end(), a.pt.y + tol);
    const float* da = desc_left.ptr<float>(i);
    for (auto it = lo; it != hi; ++it) {
      const int j = right_by_row[it - right_rows.begin()];
      const cv::KeyPoint& b = kp_right[j];
      const double d = a.pt.x - b.pt.x;
      // Keypoint disparity may move by up to the correlation search under refinement.
      if (d < options_.min_disparity_px - 1.0 || d > options_.max_disparity_px + 1.0) continue;
      const double scale = std::max(a.size, b.size) / std::max(1e-6f, std::min(a.size, b.size));
      if (scale > options_.max_scale_ratio) continue;
      const float dist = L2(da, desc_right.ptr<float>(j), desc_left.cols);
      candidates[i].push_back({j, dist});
      if (dist < best_left_distance[j]) {
        best_left_distance[j] = dist;
        best_left_of_right[j] = i;
      }
    }
  }

  cv::Mat grey_left_f, grey_right_f;
  if (options_.subpixel == SubpixelMethod::kCorrelation) {
    grey_left.convertTo(grey_left_f, CV_32F);
    grey_right.convertTo(grey_right_f, CV_32F);
  }
  const int h = options_.correlation_half_window_px;
  const int search = options_.correlation_search_px;
  const cv::Size patch_size(2 * h + 1, 2 * h + 1);
  const double width = left.cols, height = left.rows;

  std::vector<int> kept_rows;
  for (int i = 0; i < n_left; ++i) {
    const std::vector<Candidate>& cands = candidates[i];
    if (cands.empty()) continue;
    Candidate best{-1, std::numeric_limits<float>::max()};
    float second = std::numeric_limits<float>::max();
    for (const Candidate& c : cands) {
      if (c.distance < best.distance) {
        second = best.distance;
        best = c;
      } else if (c.distance < second) {
        second = c.distance;
      }
    }
    if (best.distance > options_.max_descriptor_distance) continue;
    if (second < std::numeric_limits<float>::max() && !(best.distance < options_.ratio * second))
      continue;
    if (options_.left_right_check && best_left_of_right[best.right] != i) continue;

    const cv::KeyPoint& a = kp_left[i];
    const cv::KeyPoint& b = kp_right[best.right];
    double disparity = a.pt.x - b.pt.x;
    if (options_.subpixel == SubpixelMethod::kCorrelation) {
      const double u = a.pt.x, v = a.pt.y;
      const double margin = h + 1.0;
      const double u_right_min = u - disparity - search - margin;
      const double u_right_max = u - disparity + search + margin;
      if (u - margin >= 0 && u + margin < width && v - margin >= 0 && v + margin < height &&
          u_right_min >= 0 && u_right_max < width) {
        cv::Mat patch_left, patch_right;
        cv::getRectSubPix(grey_left_f, patch_size, cv::Point2f(a.pt.x, a.pt.y), patch_left);
        std::vector<double> ncc(2 * search + 1);
        for (int s = -search; s <= search; ++s) {
          const float ur = static_cast<float>(u - (disparity + s));
          cv::getRectSubPix(grey_right_f, patch_size, cv::Point2f(ur, a.pt.y), patch_right);
          ncc[s + search] = Ncc(patch_left, patch_right);
        }
        const int peak = static_cast<int>(std::max_element(ncc.begin(), ncc.end()) - ncc.begin());
        if (peak > 0 && peak < 2 * search && ncc[peak] >= options_.min_correlation) {
          const double cm = ncc[peak - 1], c0 = ncc[peak], cp = ncc[peak + 1];
          const double denom = cm - 2.0 * c0 + cp;
          const double offset = denom < 0 ? 0.5 * (cm - cp) / denom : 0.0;
          disparity += (peak - search) + offset;
        }
      }
    }
    if (disparity < options_.min_disparity_px || disparity > options_.max_disparity_px) continue;

    StereoMatch m;
    m.uv = Eigen::Vector2d(a.pt.x, a.pt.y);
    m.disparity_px = disparity;
    m.left_index = i;
    m.right_index = best.right;
    m.size_px = a.size;
    m.descriptor_distance = best.distance;
    out.matches.push_back(m);
    kept_rows.push_back(i);
  }
  out.descriptors = cv::Mat(static_cast<int>(kept_rows.size()), 128, CV_32F);
  for (size_t k = 0; k < kept_rows.size(); ++k) {
    desc_left.row(kept_rows[k]).copyTo(out.descriptors.row(static_cast<int>(k)));
  }
  return out;
}

StereoFeature StereoFeatureExtractor::Triangulate(const Eigen::Vector2d& uv, double disparity_px,
                                                  const StereoCalibration& c) const {
  NBV_DEMAND(disparity_px > 0, "Triangulate needs a positive disparity");
  const double d = disparity_px;
  const double Z = c.fx() * c.baseline_m / d;
  const double X = (uv.x() - c.cx()) * Z / c.fx();
  const double Y = (uv.y() - c.cy()) * Z / c.fy();
  StereoFeature f;
  f.p_C = Eigen::Vector3d(X, Y, Z);
  f.uv = uv;
  f.disparity_px = d;
  // J = d(X, Y, Z) / d(u, v, d).
  Eigen::Matrix3d J;
  J << Z / c.fx(), 0.0, -X / d,
       0.0, Z / c.fy(), -Y / d,
       0.0, 0.0, -Z / d;
  const Eigen::Vector3d var(options_.pixel_sigma_px * options_.pixel_sigma_px,
                            options_.pixel_sigma_px * options_.pixel_sigma_px,
                            options_.disparity_sigma_px * options_.disparity_sigma_px);
  f.cov_C = J * var.asDiagonal() * J.transpose();
  return f;
}

Measurement StereoFeatureExtractor::Extract(const StereoFrame& frame,
                                            const StereoCalibration& calibration) const {
  if (frame.left.size() != calibration.size || frame.right.size() != calibration.size) {
    std::ostringstream os;
    os << "stereo frame: left image " << frame.left.cols << "x" << frame.left.rows
       << ", right image " << frame.right.cols << "x" << frame.right.rows
       << " do not match the calibration's " << calibration.size.width << "x"
       << calibration.size.height;
    throw std::invalid_argument(os.str());
  }
  const StereoMatches matches = Match(frame.left, frame.right);
  Measurement m;
  m.stamp_s = frame.stamp_s;
  m.features.reserve(matches.matches.size());
  for (const StereoMatch& s : matches.matches) {
    m.features.push_back(Triangulate(s.uv, s.disparity_px, calibration));
  }
  m.descriptors = matches.descriptors;
  return m;
}

}  // namespace nbv
