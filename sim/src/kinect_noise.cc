// Kinect v1 noise model (see the header for the sources of each term).
#include "graspdb/sim/kinect_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace graspdb::sim {
namespace {

// Counter-based draws: every pixel has its own stream, derived from the seed
// and its index (SplitMix64), so a pixel's noise does not depend on any
// other pixel and the image can be processed in any order. Platform
// independent, unlike the standard distributions.
class PixelRng {
 public:
  PixelRng(uint64_t seed, uint64_t pixel) : state_(seed ^ (pixel * 0x9E3779B97F4A7C15ull)) { Next(); }
  double Uniform() { return double(Next() >> 11) * 0x1.0p-53; }
  // Two independent standard normals (Marsaglia's polar method: no trigonometry).
  void Gaussians(double* a, double* b) {
    double x, y, r2;
    do {
      x = 2 * Uniform() - 1;
      y = 2 * Uniform() - 1;
      r2 = x * x + y * y;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double f = std::sqrt(-2.0 * std::log(r2) / r2);
    *a = x * f;
    *b = y * f;
  }

 private:
  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t state_;
};

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace

std::vector<float> ApplyKinectNoise(const DepthImage& clean, const primitives::Camera& camera, const KinectNoise& k,
                                    uint64_t seed) {
  const int W = clean.width, H = clean.height;
  std::vector<float> out(clean.depth.size(), kNaN);
  auto in_range = [&](double z) { return std::isfinite(z) && z >= k.min_range && z <= k.max_range; };
  if (!k.enabled) {
    for (size_t i = 0; i < out.size(); ++i)
      if (in_range(clean.depth[i])) out[i] = clean.depth[i];
    return out;
  }
  const float cos_grazing_start = float(std::cos(k.grazing_start));
  // Nearest depth within edge_width along the row and the column of each
  // pixel (a cross-shaped min filter, two passes).
  std::vector<float> nearest(clean.depth.size(), INFINITY);
  if (k.dropouts) {
    auto at = [&](int u, int v) {
      const float z = clean.depth[size_t(v) * size_t(W) + size_t(u)];
      return std::isfinite(z) ? z : float(INFINITY);
    };
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        float m = INFINITY;
        for (int d = -k.edge_width; d <= k.edge_width; ++d) {
          if (u + d >= 0 && u + d < W) m = std::min(m, at(u + d, v));
          if (v + d >= 0 && v + d < H) m = std::min(m, at(u, v + d));
        }
        nearest[size_t(v) * size_t(W) + size_t(u)] = m;
      }
  }
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const size_t i = size_t(v) * size_t(W) + size_t(u);
      if (!std::isfinite(clean.depth[i])) continue;
      PixelRng rng(seed, i);
      size_t src = i;
      if (k.lateral) {
        double g_u, g_v;
        rng.Gaussians(&g_u, &g_v);
        const double theta = std::acos(std::clamp(double(clean.incidence[i]), 0.0, 1.0));
        const double sigma_px = 0.8 + 0.035 * theta / std::max(M_PI / 2 - theta, 1e-3);
        const int su = std::clamp(int(std::lround(u + sigma_px * g_u)), 0, W - 1);
        const int sv = std::clamp(int(std::lround(v + sigma_px * g_v)), 0, H - 1);
        src = size_t(sv) * size_t(W) + size_t(su);
      }
      double z = clean.depth[src];
      if (!std::isfinite(z)) continue;
      if (k.dropouts) {
        if (clean.incidence[src] < cos_grazing_start) {
          const double theta = std::acos(std::clamp(double(clean.incidence[src]), 0.0, 1.0));
          const double p = std::clamp((theta - k.grazing_start) / (k.grazing_end - k.grazing_start), 0.0, 1.0);
          if (rng.Uniform() < p) continue;
        }
        // The far side of a depth jump: a nearer neighbour within edge_width.
        const bool shadowed = z - nearest[src] > k.edge_jump;
        if (shadowed && rng.Uniform() < k.edge_dropout) continue;
      }
      const double q = k.QuantizationStep(z, camera.fx);
      if (k.axial) {
        double g_z, unused;
        rng.Gaussians(&g_z, &unused);
        const double sigma = KinectNoise::AxialSigma(z);
        const double gaussian =
            k.quantization ? std::sqrt(std::max(sigma * sigma - q * q / 12.0, 0.01 * sigma * sigma)) : sigma;
        z += gaussian * g_z;
      }
      if (k.quantization) {
        const double quantum = k.subpixel;
        const double disparity = k.baseline * camera.fx / z;
        z = k.baseline * camera.fx / (std::round(disparity / quantum) * quantum);
      }
      if (in_range(z)) out[i] = float(z);
    }
  }
  return out;
}

}  // namespace graspdb::sim
