// IIO illuminance sensor over sysfs (see header).
#include "footfollow/hal/linux/iio_light_sensor.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <filesystem>
#include <system_error>

namespace ff::hal {
namespace {

bool exists(const std::string& p) { return ::access(p.c_str(), R_OK) == 0; }

}  // namespace

// Grammar: [+-] digits [. digits] [(e|E) [+-] digits], then only whitespace. Decided cases:
// "+-5", "--5", "+ 5" (one sign, touching the digits), "5e", "5.", ".5", "" and "nan"/"inf"
// are rejected: the kernel prints "%d" or "%d.%0Nu" (a sign, digits, a dot with digits), so
// anything else is a broken driver or a torn read, not a reading.
std::optional<double> parseIioValue(std::string_view t) noexcept {
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ' || t.back() == '\t' || t.back() == '\r')) t.remove_suffix(1);
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
    return i > from;
  };
  const auto sign = [&] {
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  };
  sign();
  if (!digits()) return std::nullopt;
  if (i < t.size() && t[i] == '.' && (++i, !digits())) return std::nullopt;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    sign();
    if (!digits()) return std::nullopt;
  }
  if (i != t.size()) return std::nullopt;
  std::string_view body = t;
  if (body.front() == '+') body.remove_prefix(1);  // from_chars takes no '+'
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(body.data(), body.data() + body.size(), v);
  if (ec != std::errc{} || ptr != body.data() + body.size()) return std::nullopt;  // out of range too
  return v;
}

Status IioLightSensor::open() {
  open_ = false;
  namespace fs = std::filesystem;
  std::error_code ec;
  auto probe = [&](const std::string& dir) -> bool {
    const bool in = exists(dir + "/in_illuminance_input");
    const bool raw = exists(dir + "/in_illuminance_raw");
    if (!in && !raw) return false;
    dev_path_ = dir;
    processed_ = in;
    input_path_ = dir + "/in_illuminance_input";
    raw_path_ = dir + "/in_illuminance_raw";
    scale_path_ = dir + "/in_illuminance_scale";
    offset_path_ = dir + "/in_illuminance_offset";
    has_scale_ = exists(scale_path_);
    has_offset_ = exists(offset_path_);
    return true;
  };
  if (!cfg_.device.empty()) {
    const std::string dir = cfg_.sysfs_root + "/" + cfg_.device;
    if (!fs::is_directory(dir, ec)) return fail(Fault::kIo);
    if (!probe(dir)) return fail(Fault::kUnsupported);
  } else {
    fs::directory_iterator it(cfg_.sysfs_root, ec);
    if (ec) return fail(Fault::kIo);
    std::string best;
    for (const auto& e : it) {  // lowest-named device with an illuminance channel
      const std::string name = e.path().filename().string();
      if (name.rfind("iio:device", 0) != 0) continue;
      const std::string dir = e.path().string();
      if ((exists(dir + "/in_illuminance_input") || exists(dir + "/in_illuminance_raw")) && (best.empty() || dir < best))
        best = dir;
    }
    if (best.empty() || !probe(best)) return fail(Fault::kUnsupported);
  }
  open_ = true;
  return {};
}

Result<double> IioLightSensor::readValue(const std::string& path) const {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail(Fault::kIo);
  char buf[64];
  ssize_t n;
  do {
    n = ::pread(fd, buf, sizeof buf, 0);
  } while (n < 0 && errno == EINTR);
  ::close(fd);
  if (n < 0) return fail(Fault::kIo);
  if (n == static_cast<ssize_t>(sizeof buf)) return fail(Fault::kProtocol);  // far too long for a number
  auto v = parseIioValue(std::string_view(buf, static_cast<std::size_t>(n)));
  if (!v) return fail(Fault::kProtocol);
  return *v;
}

Result<LightReading> IioLightSensor::read() {
  if (!open_) return fail(Fault::kIo);
  double lux = 0.0;
  if (processed_) {
    auto v = readValue(input_path_);
    if (!v) return fail(v.error());
    lux = *v;
  } else {
    auto raw = readValue(raw_path_);
    if (!raw) return fail(raw.error());
    double scale = 1.0, offset = 0.0;
    if (has_scale_) {
      auto s = readValue(scale_path_);
      if (!s) return fail(s.error());
      scale = *s;
    }
    if (has_offset_) {
      auto o = readValue(offset_path_);
      if (!o) return fail(o.error());
      offset = *o;
    }
    lux = (*raw + offset) * scale;
  }
  if (!(lux >= 0.0) || lux > cfg_.max_lux) return fail(Fault::kProtocol);
  return LightReading{static_cast<float>(lux), clock_.now_ns()};
}

}  // namespace ff::hal
