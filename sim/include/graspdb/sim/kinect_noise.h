// Kinect v1 depth noise: axial noise after Nguyen, Izadi and Lovell (2012),
// disparity quantisation, lateral noise, and missing returns at grazing
// angles and depth discontinuities. Each part can be switched off.
#pragma once

#include <cstdint>
#include <vector>

#include "graspdb/primitives/camera.h"
#include "graspdb/sim/depth_render.h"

namespace graspdb::sim {

struct KinectNoise {
  bool enabled = true;  // false: the clean depth, only range limits applied
  // Axial: sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m. Nguyen et al. measured
  // it on real (quantised) depth, so with quantisation on, the Gaussian part
  // is reduced to sqrt(sigma^2 - q^2 / 12): the total matches sigma(z).
  bool axial = true;
  // Disparity quantisation: d = baseline * fx / z in steps of `subpixel` px.
  bool quantization = true;
  double baseline = 0.075;
  double subpixel = 1.0 / 8.0;
  // Lateral: each pixel reads the depth at a position jittered by
  // sigma_L = 0.8 + 0.035 theta / (pi/2 - theta) px (theta: incidence angle).
  bool lateral = true;
  // Missing returns: beyond `grazing_start` the chance rises linearly to 1 at
  // `grazing_end` (rad); within `edge_width` px on the far side of a depth
  // jump larger than `edge_jump` (m), a return is missing with `edge_dropout`.
  bool dropouts = true;
  double grazing_start = 70.0 * M_PI / 180.0;
  double grazing_end = 85.0 * M_PI / 180.0;
  double edge_jump = 0.015;
  int edge_width = 2;
  double edge_dropout = 0.7;
  // Outside this range the sensor reports nothing (m).
  double min_range = 0.4, max_range = 4.0;

  static double AxialSigma(double z) { return primitives::KinectAxialSigma(z); }  // the runtime's model
  // The depth step of one quantum of disparity at depth z.
  double QuantizationStep(double z, double fx) const { return z * z * subpixel / (baseline * fx); }
};

// The sensor's reading of a clean render: depth per pixel (NaN: no return).
// Deterministic for a given seed.
std::vector<float> ApplyKinectNoise(const DepthImage& clean, const primitives::Camera& camera, const KinectNoise& noise,
                                    uint64_t seed);

}  // namespace graspdb::sim
