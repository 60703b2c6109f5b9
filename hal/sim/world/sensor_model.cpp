#include "footfollow/hal/sim/world/sensor_model.hpp"

#include "footfollow/core/capacity.hpp"
#include "footfollow/hal/sim/world/normal_table.hpp"

namespace ff::hal::world {
namespace dm = ff::detmath;
namespace {
constexpr float kPoissonExact = 12.0f;  // below: Poisson by table inversion; above: Gaussian
inline float sqrtf_(float x) { return __builtin_sqrtf(x); }
inline int clampi(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }
// Four-lane float vectors (GCC vector extensions: SSE2 / NEON / scalar, element-wise IEEE, no
// FMA with -ffp-contract=off, so the same bits as the scalar code).
typedef float F4 __attribute__((vector_size(16)));
typedef std::int32_t I4 __attribute__((vector_size(16)));
inline F4 splat4(float v) { return F4{v, v, v, v}; }
inline bool anyLane(I4 m) {
#if defined(__SSE2__)
  return __builtin_ia32_movmskps(reinterpret_cast<F4>(m)) != 0;
#else
  return (m[0] | m[1] | m[2] | m[3]) != 0;
#endif
}
inline F4 sqrt4(F4 v) {
#if defined(__SSE2__)
  return __builtin_ia32_sqrtps(v);
#else
  return F4{sqrtf_(v[0]), sqrtf_(v[1]), sqrtf_(v[2]), sqrtf_(v[3])};
#endif
}
double powd(double x, double p) { return x <= 0.0 ? 0.0 : dm::exp(p * dm::log(x)); }

// Why the config or the lens intrinsics cannot make a sensor (nullptr: they can).
[[nodiscard]] const char* sensorProblem(const SensorConfig& c, double f_px, double cx_px, double cy_px) noexcept {
  if (c.width_px < 8 || c.height_px < 8 || c.width_px > cap::kMaxImageWidth_px || c.height_px > cap::kMaxImageHeight_px ||
      c.width_px % 2 != 0 || c.height_px % 2 != 0)
    return "sensor: width_px/height_px must be even, >= 8 and within the frame capacity";
  if (!(c.pixelPitch_um >= 0.5 && c.pixelPitch_um <= 30.0)) return "sensor: pixelPitch_um must be in [0.5, 30]";
  if (!(c.fNumber >= 0.7 && c.fNumber <= 32.0) || !(c.lensTransmission > 0.0 && c.lensTransmission <= 1.0))
    return "sensor: fNumber [0.7, 32] or lensTransmission (0, 1] out of range";
  for (double q : c.qe)
    if (!(q > 0.0 && q <= 1.0)) return "sensor: qe must be in (0, 1]";
  if (!(c.fullWell_e >= 100.0 && c.fullWell_e <= 1e6)) return "sensor: fullWell_e must be in [100, 1e6]";
  if (!(c.darkCurrent_eps >= 0.0 && c.darkCurrent_eps <= 1e5) || !(c.readNoisePre_e >= 0.0 && c.readNoisePre_e <= 1000.0) ||
      !(c.readNoisePost_e >= 0.0 && c.readNoisePost_e <= 1000.0) || !(c.prnu >= 0.0 && c.prnu <= 0.2))
    return "sensor: dark current, read noise or prnu [0, 0.2] out of range";
  if (c.adcBits < 8 || c.adcBits > 14 || !(c.blackLevel_dn >= 0.0 && c.blackLevel_dn < 64.0))
    return "sensor: adcBits must be in [8, 14] and blackLevel_dn in [0, 64)";
  if (!(c.fps >= 1.0 && c.fps <= 240.0) || c.vblankRows < 0 || c.vblankRows > 10000) return "sensor: fps [1, 240] or vblankRows out of range";
  if (!(c.minExposure_ms > 0.0 && c.minExposure_ms <= c.maxExposure_ms && c.maxExposure_ms <= 1000.0 / c.fps + 1e-9))
    return "sensor: need 0 < minExposure_ms <= maxExposure_ms <= frame period (1000/fps)";
  if (!(c.maxGain >= 1.0 && c.maxGain <= 256.0) || !(c.gain >= 1.0 && c.gain <= c.maxGain))
    return "sensor: maxGain must be in [1, 256] and gain in [1, maxGain]";
  if (!(c.exposure_ms >= c.minExposure_ms && c.exposure_ms <= c.maxExposure_ms)) return "sensor: exposure_ms outside [min, max]";
  if (!(c.aeTarget > 0.0 && c.aeTarget < 1.0) || !(c.aeRate > 0.0 && c.aeRate <= 1.0) || !(c.wbRate >= 0.0 && c.wbRate <= 1.0))
    return "sensor: aeTarget (0,1), aeRate (0,1] or wbRate [0,1] out of range";
  for (double g : c.wbGains)
    if (!(g >= 0.25 && g <= 8.0)) return "sensor: wbGains must be in [0.25, 8]";
  if (!(f_px > 10.0 && dm::isFinite(cx_px) && dm::isFinite(cy_px))) return "sensor: bad lens intrinsics";
  return nullptr;
}

// Fixed pattern gain of every pixel (w x h): cos^4 natural vignetting times PRNU (its own
// stream, so it never changes with the temporal noise).
void fixedPattern(const SensorConfig& c, double f_px, double cx_px, double cy_px, float* pixGain) noexcept {
  const int w = c.width_px, h = c.height_px;
  Pcg32 fpn(c.seed ^ 0xF1A7F1E1D0000001ULL, 0x51D0BEEFULL);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double g = 1.0;
      if (c.cos4Falloff) {
        const double dx = (x - cx_px) / f_px, dy = (y - cy_px) / f_px;
        const double c2 = 1.0 / (1.0 + dx * dx + dy * dy);
        g = c2 * c2;
      }
      g = g * (1.0 + c.prnu * static_cast<double>(normal(fpn)));
      pixGain[static_cast<std::size_t>(y) * w + x] = static_cast<float>(g);
    }
  }
}

}  // namespace

Result<std::unique_ptr<RadiometricSensor>> RadiometricSensor::create(const SensorConfig& c, double f_px, double cx_px,
                                                                      double cy_px, const char** why) {
  if (why != nullptr) *why = nullptr;
  if (const char* problem = sensorProblem(c, f_px, cx_px, cy_px)) {
    if (why != nullptr) *why = problem;
    return fail(Fault::kBadArgument);
  }
  std::unique_ptr<RadiometricSensor> s(new RadiometricSensor(c));
  const int w = c.width_px, h = c.height_px;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  s->pixGain_ = std::make_unique<float[]>(n);
  s->raw_ = std::make_unique<std::uint16_t[]>(static_cast<std::size_t>(w + 2) * (h + 2));
  s->yuyv_ = std::make_unique<std::uint8_t[]>(n * 2);
  if (c.bgrOutput) s->bgr_ = std::make_unique<std::uint8_t[]>(n * 3);
  fixedPattern(c, f_px, cx_px, cy_px, s->pixGain_.get());
  // sRGB tone curve (IEC 61966-2-1) on 4096 steps.
  for (int i = 0; i < 4096; ++i) {
    const double v = i / 4095.0;
    const double t = v <= 0.0031308 ? 12.92 * v : 1.055 * powd(v, 1.0 / 2.4) - 0.055;
    s->tone_[i] = static_cast<std::uint8_t>(clampi(static_cast<int>(t * 255.0 + 0.5), 0, 255));
  }
  // Poisson CDF tables for mu = i / kPoissonSteps, as 24-bit thresholds (detmath, so identical
  // everywhere).
  for (int i = 0; i <= kPoissonTables; ++i) {
    const double mu = static_cast<double>(i) / kPoissonSteps;
    double p = dm::exp(-mu), cdf = p;
    for (int k = 0; k < kPoissonMaxK; ++k) {
      const double th = cdf * 16777216.0;
      s->poissonCdf_[i][k] = k == kPoissonMaxK - 1 || th >= 16777216.0 ? 16777216u : static_cast<std::uint32_t>(th);
      p = p * mu / static_cast<double>(k + 1);
      cdf = cdf + p;
    }
  }
  s->rowTime_s_ = 1.0 / (c.fps * (h + c.vblankRows));
  s->maxDn_ = static_cast<float>((1 << c.adcBits) - 1);
  s->black_ = static_cast<float>(c.blackLevel_dn);
  s->fullWell_ = static_cast<float>(c.fullWell_e);
  s->k0_ = (s->maxDn_ - s->black_) / c.fullWell_e;
  s->lut_ = std::make_unique<std::uint8_t[]>(3 * (4 * static_cast<std::size_t>(s->maxDn_) + 1));
  s->idx_ = std::make_unique<std::uint16_t[]>(3 * static_cast<std::size_t>(w));
  s->normal16_ = normalTable16();
  // Single-Gaussian path while mu + 5 sqrt(mu) < full well, i.e. sqrt(mu) < (sqrt(25 + 4 FW) - 5) / 2.
  const double sm = 0.5 * (dm::sqrt(25.0 + 4.0 * c.fullWell_e) - 5.0);
  s->gaussMax_e_ = static_cast<float>(sm * sm);
  s->reset();
  return s;
}

void RadiometricSensor::reset() noexcept {
  rng_.reseed(c_.seed, 0x5EED0F5E05E0ULL);
  exposure_s_ = c_.exposure_ms * 1e-3;
  gain_ = c_.gain;
  autoExposure_ = c_.autoExposure;
  wb_ = c_.wbGains;
}

void RadiometricSensor::setManualExposure(double exposure_ms, double gain) noexcept {
  autoExposure_ = false;
  if (dm::isFinite(exposure_ms)) {
    const double maxRows = static_cast<double>(static_cast<long long>(c_.maxExposure_ms * 1e-3 / rowTime_s_));
    const double minRows0 = dm::roundNearest(c_.minExposure_ms * 1e-3 / rowTime_s_);
    const double minRows = minRows0 < 1.0 ? 1.0 : minRows0;
    const double e_ms = exposure_ms < 0.0 ? 0.0 : (exposure_ms > c_.maxExposure_ms ? c_.maxExposure_ms : exposure_ms);
    double rows = dm::roundNearest(e_ms * 1e-3 / rowTime_s_);
    rows = rows > maxRows ? maxRows : (rows < minRows ? minRows : rows);
    exposure_s_ = rows * rowTime_s_;
  }
  if (dm::isFinite(gain)) gain_ = gain < 1.0 ? 1.0 : (gain > c_.maxGain ? c_.maxGain : gain);
}

FrameExposure RadiometricSensor::beginFrame(const std::array<double, 3>& photons) noexcept {
  const double area_m2 = c_.pixelPitch_um * c_.pixelPitch_um * 1e-12;
  // Sensor-plane illuminance per scene lux for rho = 1: E_s = tau * E / (4 N^2) (L = E / pi).
  const double optics = c_.lensTransmission / (4.0 * c_.fNumber * c_.fNumber);
  for (int b = 0; b < 3; ++b)
    ePerLux_[b] = static_cast<float>(c_.qe[b] * photons[b] * optics * area_m2 * exposure_s_);
  dnPerE_ = static_cast<float>(k0_ * gain_);
  const double post = c_.readNoisePost_e / gain_;
  readSigma_e_ = static_cast<float>(dm::sqrt(c_.readNoisePre_e * c_.readNoisePre_e + post * post));
  dark_e_ = static_cast<float>(c_.darkCurrent_eps * exposure_s_);
  sum_ = {0, 0, 0};
  count_ = {0, 0, 0};
  saturated_ = 0;
  cur_ = FrameExposure{exposure_s_ * 1e3, gain_, wb_, 0.0, 0.0};
  return cur_;
}

float RadiometricSensor::sampleShot(float mu) noexcept {
  if (mu < kPoissonExact) {
    if (mu <= 0.0f) return 0.0f;
    // Poisson(mu) as a mixture of the two tabulated neighbours mu_lo, mu_hi = mu_lo + 1/8 with
    // weights giving the exact mean (variance off by < 1/64 e-^2). One 32-bit draw: 8 bits pick
    // the table, 24 bits invert its CDF, searching from the mode.
    const float fi = mu * static_cast<float>(kPoissonSteps);
    int i = static_cast<int>(fi);
    const auto frac8 = static_cast<std::uint32_t>((fi - static_cast<float>(i)) * 256.0f);
    const std::uint32_t r = rng_.next();
    if ((r & 0xFFu) < frac8) ++i;
    const std::uint32_t u = r >> 8;
    const auto& cdf = poissonCdf_[i];
    int k = i / kPoissonSteps;
    if (u >= cdf[k]) {
      while (k < kPoissonMaxK - 1 && u >= cdf[k]) ++k;
    } else {
      while (k > 0 && u < cdf[k - 1]) --k;
    }
    return static_cast<float>(k);
  }
  const float n = mu + sqrtf_(mu) * normal(rng_);
  return n < 0.0f ? 0.0f : n;
}

void RadiometricSensor::exposeRow(int y, const float* mean) noexcept {
  const int w = c_.width_px;
  std::uint16_t* out = raw_.get() + static_cast<std::size_t>(y + 1) * (w + 2) + 1;
  const float rs = readSigma_e_, rs2 = rs * rs, dark = dark_e_, fw = fullWell_, k = dnPerE_, blk = black_, mx = maxDn_;
  const float gMax = gaussMax_e_;
  // One standard normal per pixel, two per 32-bit draw (normal_table.hpp), drawn inside the pixel
  // loop so the generator's multiply chain overlaps the arithmetic.
  const float* nt = normal16_;
  const auto scalarPixel = [&](int x, float zx) -> std::int32_t {
    const float mu = mean[x] + dark;
    float ne;
    if (mu < kPoissonExact) {
      ne = sampleShot(mu) + rs * zx;
    } else if (mu < gMax) {
      ne = mu + sqrtf_(mu + rs2) * zx;
    } else {
      float shot = mu + sqrtf_(mu) * zx;
      if (shot > fw) shot = fw;
      ne = shot + rs * normal(rng_);
    }
    float dn = blk + k * ne + 0.5f;
    dn = dn < 0.0f ? 0.0f : (dn > mx ? mx : dn);
    const auto q = static_cast<std::uint16_t>(dn);
    out[x] = q;
    return q;
  };
  const F4 vDark = splat4(dark), vRs2 = splat4(rs2), vK = splat4(k), vBlk = splat4(blk + 0.5f), vZero = splat4(0.0f),
           vMx = splat4(mx), vLo = splat4(kPoissonExact), vHi = splat4(gMax);
  const auto maxQ = static_cast<std::int32_t>(mx);
  I4 vSum = {0, 0, 0, 0}, vSat = {0, 0, 0, 0};  // lanes 0, 2: even columns; 1, 3: odd
  int x = 0;
  for (; x + 4 <= w; x += 4) {
    F4 m;
    __builtin_memcpy(&m, mean + x, sizeof m);
    const std::uint32_t ra = rng_.next(), rb = rng_.next();
    const F4 zz = {normalHi(nt, ra), normalLo(nt, ra), normalHi(nt, rb), normalLo(nt, rb)};
    const F4 mu = m + vDark;
    const I4 special = (mu < vLo) | (mu >= vHi);
    F4 dn = vBlk + vK * (mu + sqrt4(mu + vRs2) * zz);
    dn = dn < vZero ? vZero : dn;
    dn = dn > vMx ? vMx : dn;
    I4 q = __builtin_convertvector(dn, I4);
    if (anyLane(special)) [[unlikely]] {
      for (int i = 0; i < 4; ++i)
        if (special[i] != 0) q[i] = scalarPixel(x + i, zz[i]);
    }
    out[x] = static_cast<std::uint16_t>(q[0]);
    out[x + 1] = static_cast<std::uint16_t>(q[1]);
    out[x + 2] = static_cast<std::uint16_t>(q[2]);
    out[x + 3] = static_cast<std::uint16_t>(q[3]);
    vSum += q;
    vSat -= q >= maxQ;  // true lanes are -1
  }
  std::int32_t s0 = vSum[0] + vSum[2], s1 = vSum[1] + vSum[3], sat = vSat[0] + vSat[1] + vSat[2] + vSat[3];
  const std::uint32_t rt = x < w ? rng_.next() : 0u;
  for (; x < w; ++x) {  // w % 4 == 2: the last pair
    const std::int32_t q = scalarPixel(x, (x & 1) == 0 ? normalHi(nt, rt) : normalLo(nt, rt));
    if ((x & 1) == 0) s0 += q; else s1 += q;
    sat += q >= maxQ ? 1 : 0;
  }
  const std::int64_t half = w / 2, blkI = static_cast<std::int64_t>(c_.blackLevel_dn);
  if ((y & 1) == 0) {
    sum_[0] += s0 - half * blkI; count_[0] += half;
    sum_[1] += s1 - half * blkI; count_[1] += half;
  } else {
    sum_[1] += s0 - half * blkI; count_[1] += half;
    sum_[2] += s1 - half * blkI; count_[2] += half;
  }
  saturated_ += sat;
}

namespace {
// Bilinear demosaic (sums of 4 or 2x2 neighbours, scaled x4), tone LUT, BT.601 limited-range
// YUYV (and BGR) of one row, two pixels at a time; specialised per row parity and output set.
typedef std::uint16_t U8x16 __attribute__((vector_size(16)));  // 8 lanes of uint16
inline U8x16 load8(const std::uint16_t* p) {
  U8x16 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
// LUT indices (demosaic sums x4) of one row: neighbour sums eight pixels at a time (uint16 is
// enough: 4 x (2^14 - 1) < 2^16), the colour at each site picked by the column parity.
template <bool kEven>
void demosaicIndices(const std::uint16_t* up, const std::uint16_t* cu, const std::uint16_t* dn, int w, std::uint16_t* iR,
                     std::uint16_t* iG, std::uint16_t* iB) noexcept {
  const U8x16 evenLane = {0xFFFF, 0, 0xFFFF, 0, 0xFFFF, 0, 0xFFFF, 0};
  const auto pick = [&](U8x16 evenV, U8x16 oddV) { return (evenLane & evenV) | (~evenLane & oddV); };
  int x = 0;
  for (; x + 8 <= w; x += 8) {
    const U8x16 c = load8(cu + x), h = load8(cu + x - 1) + load8(cu + x + 1), v = load8(up + x) + load8(dn + x);
    const U8x16 d = load8(up + x - 1) + load8(up + x + 1) + load8(dn + x - 1) + load8(dn + x + 1);
    const U8x16 c4 = c << 2, hv = h + v, h2 = h << 1, v2 = v << 1;
    U8x16 r, g, b;
    if constexpr (kEven) {  // R G
      r = pick(c4, h2); g = pick(hv, c4); b = pick(d, v2);
    } else {  // G B
      r = pick(v2, d); g = pick(c4, hv); b = pick(h2, c4);
    }
    __builtin_memcpy(iR + x, &r, sizeof r);
    __builtin_memcpy(iG + x, &g, sizeof g);
    __builtin_memcpy(iB + x, &b, sizeof b);
  }
  for (; x < w; ++x) {
    const int c4 = 4 * cu[x], h = cu[x - 1] + cu[x + 1], v = up[x] + dn[x];
    const int d = up[x - 1] + up[x + 1] + dn[x - 1] + dn[x + 1];
    const bool e = (x & 1) == 0;
    int r, g, b;
    if constexpr (kEven) { r = e ? c4 : 2 * h; g = e ? h + v : c4; b = e ? d : 2 * v; }
    else { r = e ? 2 * v : d; g = e ? c4 : h + v; b = e ? 2 * h : c4; }
    iR[x] = static_cast<std::uint16_t>(r); iG[x] = static_cast<std::uint16_t>(g); iB[x] = static_cast<std::uint16_t>(b);
  }
}

// Bilinear demosaic (sums of 4 or 2x2 neighbours, scaled x4), tone LUT, BT.601 limited-range
// YUYV (and BGR) of one row, two pixels at a time.
template <bool kBgr>
void toneRow(const std::uint16_t* iR, const std::uint16_t* iG, const std::uint16_t* iB, int w, const std::uint8_t* lr,
             const std::uint8_t* lg, const std::uint8_t* lb, std::uint8_t* yu, std::uint8_t* bg) noexcept {
  for (int x = 0; x < w; x += 2) {
    const int r0 = lr[iR[x]], g0 = lg[iG[x]], b0 = lb[iB[x]], r1 = lr[iR[x + 1]], g1 = lg[iG[x + 1]], b1 = lb[iB[x + 1]];
    const int y0 = ((66 * r0 + 129 * g0 + 25 * b0 + 128) >> 8) + 16;
    const int y1 = ((66 * r1 + 129 * g1 + 25 * b1 + 128) >> 8) + 16;
    const int ra = r0 + r1, ga = g0 + g1, ba = b0 + b1;  // pair sums (x2)
    const int u = ((-38 * ra - 74 * ga + 112 * ba + 256) >> 9) + 128;
    const int v = ((112 * ra - 94 * ga - 18 * ba + 256) >> 9) + 128;
    yu[2 * x] = static_cast<std::uint8_t>(y0);
    yu[2 * x + 1] = static_cast<std::uint8_t>(clampi(u, 16, 240));
    yu[2 * x + 2] = static_cast<std::uint8_t>(y1);
    yu[2 * x + 3] = static_cast<std::uint8_t>(clampi(v, 16, 240));
    if constexpr (kBgr) {
      bg[3 * x] = static_cast<std::uint8_t>(b0); bg[3 * x + 1] = static_cast<std::uint8_t>(g0); bg[3 * x + 2] = static_cast<std::uint8_t>(r0);
      bg[3 * x + 3] = static_cast<std::uint8_t>(b1); bg[3 * x + 4] = static_cast<std::uint8_t>(g1); bg[3 * x + 5] = static_cast<std::uint8_t>(r1);
    }
  }
}
}  // namespace

FrameExposure RadiometricSensor::endFrame() noexcept {
  const int w = c_.width_px, h = c_.height_px, W = w + 2;
  std::uint16_t* r = raw_.get();
  // Reflect a 1-pixel border (keeps the Bayer phase).
  for (int y = 1; y <= h; ++y) {
    r[static_cast<std::size_t>(y) * W] = r[static_cast<std::size_t>(y) * W + 2];
    r[static_cast<std::size_t>(y) * W + w + 1] = r[static_cast<std::size_t>(y) * W + w - 1];
  }
  for (int x = 0; x < W; ++x) {
    r[x] = r[static_cast<std::size_t>(2) * W + x];
    r[static_cast<std::size_t>(h + 1) * W + x] = r[static_cast<std::size_t>(h - 1) * W + x];
  }
  // Per-frame tone LUTs with white balance: index = DN - black (x4 for the demosaic sums).
  const int range = static_cast<int>(maxDn_) - static_cast<int>(black_);
  // Indexed by 4 x DN (the demosaic sums) directly; entries below the black level are 0.
  const int lutN = 4 * static_cast<int>(maxDn_) + 1;
  const int blk4 = 4 * static_cast<int>(black_);
  std::uint8_t* lut[3] = {lut_.get(), lut_.get() + lutN, lut_.get() + 2 * lutN};
  for (int b = 0; b < 3; ++b) {
    const double scale = wb_[b] * 4095.0 / (4.0 * range);
    for (int i = 0; i < lutN; ++i) {
      const double v = (i - blk4) * scale;
      lut[b][i] = tone_[v <= 0.0 ? 0 : (v >= 4095.0 ? 4095 : static_cast<int>(v + 0.5))];
    }
  }
  const std::uint8_t* lr = lut[0];
  const std::uint8_t* lg = lut[1];
  const std::uint8_t* lb = lut[2];
  std::uint8_t* yuAll = yuyv_.get();
  std::uint8_t* bgAll = bgr_.get();
  const bool wantBgr = bgAll != nullptr;
  for (int y = 0; y < h; ++y) {
    const std::uint16_t* up = r + static_cast<std::size_t>(y) * W + 1;
    const std::uint16_t* cu = up + W;
    const std::uint16_t* dn = cu + W;
    std::uint8_t* yu = yuAll + static_cast<std::size_t>(y) * w * 2;
    std::uint8_t* bg = wantBgr ? bgAll + static_cast<std::size_t>(y) * w * 3 : nullptr;
    std::uint16_t* iR = idx_.get();
    std::uint16_t* iG = iR + w;
    std::uint16_t* iB = iG + w;
    if ((y & 1) == 0) demosaicIndices<true>(up, cu, dn, w, iR, iG, iB);
    else demosaicIndices<false>(up, cu, dn, w, iR, iG, iB);
    if (wantBgr) toneRow<true>(iR, iG, iB, w, lr, lg, lb, yu, bg);
    else toneRow<false>(iR, iG, iB, w, lr, lg, lb, yu, bg);
  }
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::array<double, 3> mean{};
  for (int b = 0; b < 3; ++b)
    mean[b] = count_[b] > 0 ? static_cast<double>(sum_[b]) / static_cast<double>(count_[b]) / range : 0.0;
  cur_.meanSignal = 0.299 * wb_[0] * mean[0] + 0.587 * wb_[1] * mean[1] + 0.114 * wb_[2] * mean[2];
  cur_.saturatedFraction = static_cast<double>(saturated_) / static_cast<double>(n);
  const FrameExposure done = cur_;
  updateControls(mean);
  return done;
}

void RadiometricSensor::updateControls(const std::array<double, 3>& mean) noexcept {
  if (c_.whiteBalance == WhiteBalance::kGreyWorld && mean[1] > 1e-4) {
    for (int b = 0; b < 3; b += 2) {
      double target = mean[b] > 1e-5 ? mean[1] / mean[b] : 8.0;
      target = target < 0.25 ? 0.25 : (target > 8.0 ? 8.0 : target);
      wb_[b] = wb_[b] + c_.wbRate * (target - wb_[b]);
    }
    wb_[1] = 1.0;
  }
  if (!autoExposure_) return;
  const double m = cur_.meanSignal;
  double ratio = m > 1e-5 ? c_.aeTarget / m : 16.0;
  ratio = ratio < 1.0 / 16.0 ? 1.0 / 16.0 : (ratio > 16.0 ? 16.0 : ratio);
  const double evMin = c_.minExposure_ms * 1e-3, evMax = c_.maxExposure_ms * 1e-3 * c_.maxGain;
  double ev = exposure_s_ * gain_ * dm::exp(c_.aeRate * dm::log(ratio));
  ev = ev < evMin ? evMin : (ev > evMax ? evMax : ev);
  // Exposure first, in whole rows, up to the frame-period limit; then gain in 1/16 steps.
  const double maxRows = static_cast<double>(static_cast<long long>(c_.maxExposure_ms * 1e-3 / rowTime_s_));
  const double minRows = dm::roundNearest(c_.minExposure_ms * 1e-3 / rowTime_s_) < 1.0 ? 1.0 : dm::roundNearest(c_.minExposure_ms * 1e-3 / rowTime_s_);
  double rows = dm::roundNearest(ev / rowTime_s_);
  rows = rows > maxRows ? maxRows : (rows < minRows ? minRows : rows);
  exposure_s_ = rows * rowTime_s_;
  double g = dm::roundNearest(16.0 * ev / exposure_s_) / 16.0;
  gain_ = g < 1.0 ? 1.0 : (g > c_.maxGain ? c_.maxGain : g);
}

void RadiometricSensor::blank() noexcept {
  const std::size_t n = static_cast<std::size_t>(c_.width_px) * c_.height_px;
  for (std::size_t i = 0; i < n; ++i) {
    yuyv_[2 * i] = 16;
    yuyv_[2 * i + 1] = 128;
  }
  if (bgr_) for (std::size_t i = 0; i < 3 * n; ++i) bgr_[i] = 0;
}

ImageView RadiometricSensor::yuyv() const noexcept {
  return ImageView{yuyv_.get(), c_.width_px, c_.height_px, 2 * c_.width_px, PixelFormat::kYuyv};
}
ImageView RadiometricSensor::bgr() const noexcept {
  return ImageView{bgr_.get(), c_.width_px, c_.height_px, 3 * c_.width_px, PixelFormat::kBgr24};
}

}  // namespace ff::hal::world
