#include "liraco/baseline/image_registration.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "liraco/geometry/rotation.hpp"

namespace liraco {
namespace {

cv::Mat mat_of(const BevImage& image) {
  const int n = image.grid.size();
  return cv::Mat(n, n, CV_32F, const_cast<float*>(image.pixels.data())).clone();
}

BevImage bev_of(const cv::Mat& mat, const BevGrid& grid) {
  BevImage image{grid, std::vector<float>(static_cast<std::size_t>(mat.rows) * mat.cols)};
  for (int r = 0; r < mat.rows; ++r)
    for (int c = 0; c < mat.cols; ++c)
      image.pixels[static_cast<std::size_t>(r) * mat.cols + c] = mat.at<float>(r, c);
  return image;
}

// out(p) = in(source(p)) by bilinear sampling, source given per output pixel as (row, column).
template <typename Source>
cv::Mat remapped(const cv::Mat& in, int out_rows, int out_cols, const Source& source) {
  cv::Mat map_x(out_rows, out_cols, CV_32F), map_y(out_rows, out_cols, CV_32F);
  for (int r = 0; r < out_rows; ++r)
    for (int c = 0; c < out_cols; ++c) {
      const auto [row, column] = source(r, c);
      map_x.at<float>(r, c) = static_cast<float>(column);
      map_y.at<float>(r, c) = static_cast<float>(row);
    }
  cv::Mat out;
  cv::remap(in, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

cv::Mat turned(const cv::Mat& in, double angle_rad) {
  const double centre = 0.5 * (in.rows - 1), c = std::cos(angle_rad), s = std::sin(angle_rad);
  return remapped(in, in.rows, in.cols, [&](int r, int col) {
    const double x = r - centre, y = col - centre;  // the output pixel; its source is turned back
    return std::pair<double, double>(centre + c * x + s * y, centre - s * x + c * y);
  });
}

// log(1 + |FFT|) of the windowed image, zero frequency at the centre.
cv::Mat log_magnitude_spectrum(const cv::Mat& image, const cv::Mat& window) {
  cv::Mat planes[] = {image.mul(window), cv::Mat::zeros(image.size(), CV_32F)};
  cv::Mat complex;
  cv::merge(planes, 2, complex);
  cv::dft(complex, complex);
  cv::split(complex, planes);
  cv::Mat magnitude;
  cv::magnitude(planes[0], planes[1], magnitude);
  cv::log(magnitude + 1.0f, magnitude);
  const int cx = magnitude.cols / 2, cy = magnitude.rows / 2;  // swap quadrants
  cv::Mat shifted_spectrum(magnitude.size(), magnitude.type());
  for (int r = 0; r < magnitude.rows; ++r)
    for (int c = 0; c < magnitude.cols; ++c)
      shifted_spectrum.at<float>((r + cy) % magnitude.rows, (c + cx) % magnitude.cols) =
          magnitude.at<float>(r, c);
  return shifted_spectrum;
}

// rows: radius, from a tenth to two thirds of the way out (neither the DC's blur nor the
// noisiest frequencies); columns: angle over [0, 2 pi). Each radius' mean is removed: what is
// left is how the spectrum varies with direction.
cv::Mat polar_of(const cv::Mat& spectrum, int angles) {
  const double centre_r = spectrum.rows / 2, centre_c = spectrum.cols / 2;
  const int inner = spectrum.rows / 40, outer = spectrum.rows / 6;
  cv::Mat polar = remapped(spectrum, outer - inner, angles, [&](int k, int a) {
    const double angle = 2.0 * kPi * a / angles, radius = inner + k;
    return std::pair<double, double>(centre_r + radius * std::cos(angle),
                                     centre_c + radius * std::sin(angle));
  });
  for (int k = 0; k < polar.rows; ++k) polar.row(k) -= cv::mean(polar.row(k));
  return polar;
}

// The angle (in columns) by which b's polar spectrum is a's moved, from the phase of their
// cross-power spectrum along the angle summed over the radii; sub-column by a parabola.
double angular_shift(const cv::Mat& polar_a, const cv::Mat& polar_b) {
  cv::Mat fa, fb, cross;
  cv::dft(polar_a, fa, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
  cv::dft(polar_b, fb, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
  cv::mulSpectrums(fb, fa, cross, cv::DFT_ROWS, true);
  cv::Mat summed;
  cv::reduce(cross, summed, 0, cv::REDUCE_SUM, CV_32FC2);
  cv::Mat correlation;
  cv::idft(summed, correlation, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  cv::Point peak;
  cv::minMaxLoc(correlation, nullptr, nullptr, nullptr, &peak);
  const int n = correlation.cols;
  const float before = correlation.at<float>(0, (peak.x + n - 1) % n), at = correlation.at<float>(0, peak.x),
              after = correlation.at<float>(0, (peak.x + 1) % n);
  const double curvature = before - 2.0 * at + after;
  const double shift = peak.x + (curvature < 0.0 ? 0.5 * (before - after) / curvature : 0.0);
  return shift > n / 2 ? shift - n : shift;
}

// phaseCorrelate's shift of b against a, as (rows, columns).
ImageShift phase_shift(const cv::Mat& a, const cv::Mat& b, const cv::Mat& window) {
  double response = 0.0;
  const cv::Point2d shift = cv::phaseCorrelate(a, b, window, &response);
  return {shift.y, shift.x, response};
}

}  // namespace

BevImage rotated(const BevImage& image, double angle_rad) {
  return bev_of(turned(mat_of(image), angle_rad), image.grid);
}

BevImage shifted(const BevImage& image, double rows, double columns) {
  const cv::Mat in = mat_of(image);
  return bev_of(remapped(in, in.rows, in.cols,
                         [&](int r, int c) { return std::pair<double, double>(r - rows, c - columns); }),
                image.grid);
}

ImageShift template_matching_shift(const std::vector<BevImage>& fixed, const std::vector<BevImage>& moving,
                                   int max_shift_px) {
  if (fixed.empty() || fixed.size() != moving.size())
    throw std::invalid_argument("template matching needs image pairs");
  const int n = fixed.front().grid.size();
  if (2 * max_shift_px + 8 > n)
    throw std::invalid_argument("template matching: the search is wider than the image");
  cv::Mat total = cv::Mat::zeros(2 * max_shift_px + 1, 2 * max_shift_px + 1, CV_32F);
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const cv::Mat image = mat_of(fixed[k]);
    const cv::Mat templ =
        mat_of(moving[k])(cv::Rect(max_shift_px, max_shift_px, n - 2 * max_shift_px, n - 2 * max_shift_px));
    cv::Mat result;
    cv::matchTemplate(image, templ, result, cv::TM_CCOEFF_NORMED);
    cv::patchNaNs(result, 0.0);
    total += result;
  }
  total /= static_cast<double>(fixed.size());
  cv::Point peak;
  double best = 0.0;
  cv::minMaxLoc(total, nullptr, &best, nullptr, &peak);
  const auto vertex = [](float before, float at, float after) {
    const double curvature = before - 2.0 * at + after;
    return curvature < 0.0 ? 0.5 * (before - after) / curvature : 0.0;
  };
  double dr = 0.0, dc = 0.0;
  if (peak.y > 0 && peak.y < total.rows - 1)
    dr = vertex(total.at<float>(peak.y - 1, peak.x), total.at<float>(peak.y, peak.x),
                total.at<float>(peak.y + 1, peak.x));
  if (peak.x > 0 && peak.x < total.cols - 1)
    dc = vertex(total.at<float>(peak.y, peak.x - 1), total.at<float>(peak.y, peak.x),
                total.at<float>(peak.y, peak.x + 1));
  // The template's top-left sits at (peak) in the image; unmoved it would sit at max_shift.
  return {peak.y + dr - max_shift_px, peak.x + dc - max_shift_px, best};
}

ImageRotation fourier_mellin(const BevImage& fixed, const BevImage& moving) {
  const cv::Mat a = mat_of(fixed), b = mat_of(moving);
  cv::Mat window;
  cv::createHanningWindow(window, a.size(), CV_32F);
  constexpr int kAngles = 1440;  // 0.25 deg rows; phase correlation resolves a fraction of one
  const cv::Mat polar_a = polar_of(log_magnitude_spectrum(a, window), kAngles);
  const cv::Mat polar_b = polar_of(log_magnitude_spectrum(b, window), kAngles);
  // b's spectrum is a's turned by -angle: try it both ways round and half a turn on.
  const double found = -angular_shift(polar_a, polar_b) * 2.0 * kPi / kAngles;
  ImageRotation best;
  best.shift.score = -1.0;
  for (double angle : {found, found + kPi, -found, -found + kPi}) {
    const cv::Mat turned_b = turned(b, angle);
    const ImageShift shift = phase_shift(a, turned_b, window);
    if (shift.score > best.shift.score)
      best = {std::remainder(angle, 2.0 * kPi), {-shift.rows, -shift.columns, shift.score}};
  }
  return best;
}

}  // namespace liraco
