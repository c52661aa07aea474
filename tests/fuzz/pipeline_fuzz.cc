// EtdePipeline::Process on arbitrary frames and metadata. Each input is a run of up to four
// frames into one pipeline: a straight pipe's wall seen from a camera inside it (radius,
// offset and field of view from the input, so the pose fit has something to find), with
// points overwritten by input values (NaN, ±Inf, huge, denormal, anything), and metadata from
// the input: odometer steps of any sign (backwards, NaN, Inf), gravity zero, NaN, huge or any
// direction, any index and stamp. Nothing may crash or hang; the report names its frame.
#include <cmath>
#include <limits>

#include "etde/params.h"
#include "etde/pipeline.h"
#include "fuzz_support.h"

namespace {

using etde::fuzz::Bytes;

// A float that is often one of the values parsers and fits trip on.
float SpecialOr(Bytes& in) {
  switch (in.Below(8)) {
    case 0:
      return std::numeric_limits<float>::quiet_NaN();
    case 1:
      return std::numeric_limits<float>::infinity();
    case 2:
      return -std::numeric_limits<float>::infinity();
    case 3:
      return std::numeric_limits<float>::max();
    case 4:
      return std::numeric_limits<float>::denorm_min();
    case 5:
      return 0.0f;
    default:
      return in.Take<float>();
  }
}

double SpecialOrDouble(Bytes& in) {
  switch (in.Below(8)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::max();
    case 3:
      return std::numeric_limits<double>::denorm_min();
    case 4:
      return 0.0;
    default:
      return in.Take<double>();
  }
}

void MakeFrame(Bytes& in, etde::Frame& frame, double& odometer) {
  frame.width = 1 + in.Below(96);
  frame.height = 1 + in.Below(72);
  const float radius = 0.02f + static_cast<float>(in.Below(2000)) * 1e-3f;
  const float dy = static_cast<float>(static_cast<int>(in.Below(200)) - 100) * 1e-3f;
  const float dz = static_cast<float>(static_cast<int>(in.Below(200)) - 100) * 1e-3f;
  const float half_fov = 0.2f + static_cast<float>(in.Below(100)) * 0.01f;
  frame.points.resize(static_cast<std::size_t>(frame.width) * frame.height);
  for (std::uint32_t v = 0; v < frame.height; ++v) {
    for (std::uint32_t u = 0; u < frame.width; ++u) {
      const float a = frame.width > 1 ? 2.0f * u / (frame.width - 1) - 1.0f : 0.0f;
      const float b = frame.height > 1 ? 2.0f * v / (frame.height - 1) - 1.0f : 0.0f;
      const float ry = std::tan(half_fov) * a, rz = std::tan(half_fov) * b;
      // The ray (1, ry, rz) from (0, -dy, -dz) meets the wall y² + z² = radius².
      const float qa = ry * ry + rz * rz, qb = -2.0f * (ry * dy + rz * dz);
      const float qc = dy * dy + dz * dz - radius * radius;
      const float t = qa > 0 ? (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa) : NAN;
      frame.points[static_cast<std::size_t>(v) * frame.width + u] = {t, t * ry - dy, t * rz - dz,
                                                                     100.0f};
    }
  }
  // Edits: point index, component, value.
  const std::uint32_t edits = in.Below(64);
  for (std::uint32_t e = 0; e < edits && in.left() > 0; ++e) {
    etde::PointXYZI& p = frame.points[in.Below(static_cast<std::uint32_t>(frame.points.size()))];
    float* fields[4] = {&p.x, &p.y, &p.z, &p.intensity};
    *fields[in.Below(4)] = SpecialOr(in);
  }
  frame.meta.index = in.Take<std::uint64_t>();
  frame.meta.has_stamp = (in.Take<std::uint8_t>() & 1) != 0;
  frame.meta.stamp_ns = in.Take<std::int64_t>();
  // Mostly forward at walking pace; sometimes backwards, NaN or absurd.
  odometer += in.Below(4) == 0 ? SpecialOrDouble(in) : 0.01 * (in.Below(100) + 1);
  frame.meta.odometer_m = odometer;
  switch (in.Below(4)) {
    case 0:
      frame.meta.gravity = {SpecialOrDouble(in), SpecialOrDouble(in), SpecialOrDouble(in)};
      break;
    case 1:
      frame.meta.gravity = {in.Take<double>(), in.Take<double>(), in.Take<double>()};
      break;
    default:
      frame.meta.gravity = {0.0, 0.0, 1.0};
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const etde::Params params;
  Bytes in(data, size);
  etde::EtdePipeline pipeline(params);
  etde::Frame frame;
  double odometer = 0.0;
  const std::uint32_t frames = 1 + in.Below(4);
  for (std::uint32_t k = 0; k < frames; ++k) {
    MakeFrame(in, frame, odometer);
    const etde::FrameReport& report = pipeline.Process(frame);
    ETDE_FUZZ_CHECK(report.frame_index == frame.meta.index);
  }
  return 0;
}
