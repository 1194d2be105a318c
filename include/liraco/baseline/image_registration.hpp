#pragma once
// The image baselines on bird's-eye images (bev_image.hpp), with OpenCV: template matching
// (normalised correlation, a shift to a fraction of a pixel) and the Fourier-Mellin transform
// (the rotation from the phase correlation of the polar magnitude spectra, then the shift).
// Shifts are in pixels along (rows = radar x, columns = radar y); rotations turn x into y.
#include <vector>

#include "liraco/baseline/bev_image.hpp"

namespace liraco {

struct ImageShift {
  double rows = 0.0, columns = 0.0;  // `moving` moved by this lies on `fixed`
  double score = 0.0;                // the peak's normalised correlation (phase correlation's response)
};

// The shift within +-max_shift_px that best lays each moving image on its fixed one, their
// normalised-correlation maps summed over the pairs; sub-pixel by a parabola through the peak.
ImageShift template_matching_shift(const std::vector<BevImage>& fixed, const std::vector<BevImage>& moving,
                                   int max_shift_px);

struct ImageRotation {
  double angle_rad = 0.0;  // `moving` turned by this about the image centre, then shifted, lies on `fixed`
  ImageShift shift;
};

// Fourier-Mellin on one pair: the angle from the polar magnitude spectra (its 180 deg ambiguity
// settled by which turn phase-correlates better), then the shift by phase correlation.
ImageRotation fourier_mellin(const BevImage& fixed, const BevImage& moving);

// `image` turned by angle_rad (x into y) about its centre.
BevImage rotated(const BevImage& image, double angle_rad);
// `image` moved by (rows, columns) pixels.
BevImage shifted(const BevImage& image, double rows, double columns);

}  // namespace liraco
