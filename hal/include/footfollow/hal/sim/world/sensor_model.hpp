#pragma once
// Radiometric low-light colour camera in the style of EMVA 1288 (linear model, release 3.1 /
// 4.0 Linear) followed by a webcam ISP. Per pixel, with a Bayer RGGB colour filter array:
//
//   scene:   radiance L = rho E_surface / pi                      (Lambertian, E in lx)
//   optics:  E_sensor = tau pi L / (4 N^2) * cos^4(angle)          (f-number N, transmission tau)
//   photons: mu_p = E_sensor * A * t_exp * photonsPerLux[band]     (pixel area A, exposure t_exp)
//   charge:  mu_e = eta[band] * mu_p * (1 + PRNU) + mu_dark        (band-averaged QE eta)
//   shot:    n_e ~ Poisson(mu_e) (exact inversion below 12 e-, Gaussian above), clipped at full well
//   read:    + N(0, sigma_pre^2 + (sigma_post / g)^2) e-           (noise before / after the gain)
//            (above 12 e- and 5 sigma under the full well: shot + read as one Gaussian; normals
//            from a 16-bit quantile table, two per Pcg32 draw, see normal_table.hpp)
//   ADC:     DN = round(black + K0 g n_e), clipped to [0, 2^bits - 1], K0 = (2^bits-1-black)/fullWell
//   ISP:     black subtraction, bilinear demosaic, white balance (grey world or fixed), sRGB tone
//            curve to 8 bits, BT.601 limited-range YUYV 4:2:2 (and BGR for overlays).
//   AE:      after each frame, exposure-gain product EV <- EV * (target/mean)^rate; exposure first
//            (up to the frame period, quantised to sensor rows), then analog gain up to maxGain.
// All parameters are documented with their sources in docs/simulation.md. They are the same for
// every tracking method and are never tuned per method.
// Thread: one owner. Deterministic: yes (Pcg32, ff::normal, detmath, integer ISP); the output of
// frame n depends on the seed and frames 0..n (auto exposure and white balance carry state).
// Allocation: at create() only.
#include <array>
#include <cstdint>
#include <memory>

#include "footfollow/core/image.hpp"
#include "footfollow/core/result.hpp"
#include "footfollow/core/rng.hpp"

namespace ff::hal::world {

enum class WhiteBalance : std::uint8_t { kGreyWorld, kFixed };

struct SensorConfig {
  int width_px = 640, height_px = 480;
  double pixelPitch_um = 6.0;            // OV7725-class 1/4" VGA
  double fNumber = 2.0;
  double lensTransmission = 0.90;
  bool cos4Falloff = true;               // natural vignetting, no lens-shading correction
  std::array<double, 3> qe{0.30, 0.38, 0.32};  // R, G, B band-averaged QE incl. colour filter and fill factor
  double fullWell_e = 10000.0;
  double darkCurrent_eps = 50.0;         // e-/s per pixel
  double readNoisePre_e = 5.0;           // input-referred noise before the analog gain
  double readNoisePost_e = 24.0;         // noise after the gain (ADC, column circuits), at gain 1
  double prnu = 0.01;                    // photo-response non-uniformity (1 sigma, relative)
  int adcBits = 10;
  double blackLevel_dn = 16.0;
  double fps = 30.0;
  int vblankRows = 30;                   // rows of vertical blanking (row time = period/(h+vblank))
  double minExposure_ms = 0.1;
  double maxExposure_ms = 33.0;          // <= frame period
  double maxGain = 16.0;                 // 24 dB AGC ceiling
  bool autoExposure = true;
  double aeTarget = 0.16;                // AE target: mean linear signal / full scale (~ Y 110 after gamma)
  double aeRate = 0.3;                   // fraction of the log error corrected per frame
  double exposure_ms = 10.0;             // initial (AE) or fixed (manual) exposure
  double gain = 1.0;                     // initial or fixed analog gain
  WhiteBalance whiteBalance = WhiteBalance::kGreyWorld;
  std::array<double, 3> wbGains{1.6, 1.0, 1.9};  // fixed gains (R, G, B) for kFixed; initial for grey world
  double wbRate = 0.2;                   // grey-world adaptation per frame
  bool bgrOutput = true;                 // also produce BGR24 for overlays
  std::uint64_t seed = 1;
};

// What the camera did for one frame.
struct FrameExposure {
  double exposure_ms = 0.0;
  double gain = 1.0;
  std::array<double, 3> wbGains{1.0, 1.0, 1.0};
  double meanSignal = 0.0;     // mean linear signal / full scale (what AE sees)
  double saturatedFraction = 0.0;
};

class RadiometricSensor {
 public:
  // f_px, cx_px, cy_px: the lens (for the cos^4 falloff), as in CameraRig.
  [[nodiscard]] static Result<std::unique_ptr<RadiometricSensor>> create(const SensorConfig& c, double f_px, double cx_px,
                                                                         double cy_px, const char** why = nullptr);
  [[nodiscard]] const SensorConfig& config() const noexcept { return c_; }

  // Start a frame: returns the exposure to be used; electronsPerLux gives, per band (R, G, B),
  // the mean electrons of a pixel seeing a white (rho = 1) floor lit by 1 lx at the optical axis
  // during this exposure, given photonsPerLuxSecond (from Illumination).
  [[nodiscard]] FrameExposure beginFrame(const std::array<double, 3>& photonsPerLuxSecond) noexcept;
  [[nodiscard]] const std::array<float, 3>& electronsPerLux() const noexcept { return ePerLux_; }
  // Per-pixel fixed gain (cos^4 falloff x PRNU), row-major.
  [[nodiscard]] const float* pixelGain() const noexcept { return pixGain_.get(); }
  // Band of pixel (x, y): 0 R, 1 G, 2 B (RGGB).
  static constexpr int band(int x, int y) noexcept { return (y & 1) == 0 ? ((x & 1) == 0 ? 0 : 1) : ((x & 1) == 0 ? 1 : 2); }
  // Sample one row of raw pixels from mean signal electrons (before dark current). Rows in order.
  void exposeRow(int y, const float* meanElectrons) noexcept;
  // Finish: ISP to YUYV (+ BGR), statistics, auto exposure / white balance for the next frame.
  FrameExposure endFrame() noexcept;

  [[nodiscard]] ImageView yuyv() const noexcept;
  [[nodiscard]] ImageView bgr() const noexcept;  // valid only if bgrOutput
  [[nodiscard]] const std::uint16_t* raw() const noexcept { return raw_.get(); }
  [[nodiscard]] double rowTime_s() const noexcept { return rowTime_s_; }
  // Sample a shot-noise count for mean mu (exposed for tests).
  [[nodiscard]] float sampleShot(float mu) noexcept;
  void blank() noexcept;  // fill the outputs with black (Y 16, Cb Cr 128; BGR 0); state unchanged
  void reset() noexcept;  // back to the initial exposure mode, exposure, gain, white balance and RNG state

  // Exposure control (the camera's V4L2-like controls). The next frame's exposure and gain: what
  // beginFrame() will use (chosen by AE after the last frame, or set manually).
  [[nodiscard]] double nextExposure_ms() const noexcept { return exposure_s_ * 1e3; }
  [[nodiscard]] double nextGain() const noexcept { return gain_; }
  [[nodiscard]] bool autoExposure() const noexcept { return autoExposure_; }
  // Manual mode from the next frame: exposure in whole sensor rows within [minExposure_ms,
  // maxExposure_ms] (maxExposure_ms <= the frame period), gain within [1, maxGain]. Non-finite
  // values are ignored (the current ones stay).
  void setManualExposure(double exposure_ms, double gain) noexcept;
  // Auto exposure from the next frame, starting from the current exposure and gain.
  void setAutoExposure() noexcept { autoExposure_ = true; }

 private:
  explicit RadiometricSensor(const SensorConfig& c) noexcept : c_(c) {}
  void updateControls(const std::array<double, 3>& mean) noexcept;
  SensorConfig c_;
  Pcg32 rng_;
  std::unique_ptr<float[]> pixGain_;
  std::unique_ptr<std::uint16_t[]> raw_;
  std::unique_ptr<std::uint8_t[]> yuyv_;
  std::unique_ptr<std::uint8_t[]> bgr_;
  std::unique_ptr<std::uint16_t[]> idx_;  // one row of demosaic LUT indices, R G B planes
  const float* normal16_ = nullptr;     // normal_table.hpp
  float gaussMax_e_ = 0.0f;             // single-Gaussian path below this mean (5 sigma under full well)
  std::unique_ptr<std::uint8_t[]> lut_;   // per-frame tone + white-balance tables, 3 x (4 range + 1)
  std::array<std::uint8_t, 4096> tone_{};   // linear [0, 1] in 4096 steps -> sRGB 8 bit
  static constexpr int kPoissonSteps = 8, kPoissonTables = 12 * kPoissonSteps + 8, kPoissonMaxK = 40;
  std::array<std::array<std::uint32_t, kPoissonMaxK>, kPoissonTables + 1> poissonCdf_{};  // 24-bit CDFs
  std::array<float, 3> ePerLux_{};
  std::array<std::int64_t, 3> sum_{};
  std::array<std::int64_t, 3> count_{};
  std::int64_t saturated_ = 0;
  double exposure_s_ = 0.01, gain_ = 1.0;
  bool autoExposure_ = true;
  std::array<double, 3> wb_{1.0, 1.0, 1.0};
  double rowTime_s_ = 0.0;
  double k0_ = 0.1;         // DN per electron at gain 1
  float dnPerE_ = 0.1f, readSigma_e_ = 5.0f, dark_e_ = 0.0f, fullWell_ = 10000.0f, black_ = 16.0f, maxDn_ = 1023.0f;
  FrameExposure cur_{};
};

}  // namespace ff::hal::world
