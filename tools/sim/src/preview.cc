#include "etde/sim/preview.h"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "etde/io/crash_safe_output.h"
#include "etde/io/errors.h"

namespace etde::sim {

namespace {

using Rgb = std::array<std::uint8_t, 3>;

// A perceptual-ish blue→green→yellow→red ramp for ranges (t in [0, 1]).
Rgb Ramp(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::abs(4.0 * t - 3.0), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::abs(4.0 * t - 2.0), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4.0 * t - 1.0), 0.0, 1.0);
  return {static_cast<std::uint8_t>(255 * r), static_cast<std::uint8_t>(255 * g),
          static_cast<std::uint8_t>(255 * b)};
}

class Canvas {
 public:
  Canvas(int width, int height) : width_(width), height_(height), pixels_(width * height) {}
  void Set(int x, int y, Rgb c) {
    if (x >= 0 && x < width_ && y >= 0 && y < height_) pixels_[y * width_ + x] = c;
  }
  Rgb Get(int x, int y) const { return pixels_[y * width_ + x]; }
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<Rgb>& pixels() const { return pixels_; }

 private:
  int width_;
  int height_;
  std::vector<Rgb> pixels_;
};

// Written as FILE.partial and renamed when complete (crash_safe_output.h).
void WritePng(const Canvas& canvas, const std::filesystem::path& file, const std::string& title) {
  const std::filesystem::path partial = io::PartialPath(file);
  std::unique_ptr<FILE, int (*)(FILE*)> fp(std::fopen(partial.string().c_str(), "wb"),
                                           &std::fclose);
  if (!fp) throw io::IoError(partial.string() + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    throw io::IoError("libpng: out of memory");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw io::IoError(file.string() + ": libpng failed writing the preview");
  }
  png_init_io(png, fp.get());
  png_set_compression_level(png, 9);
  png_set_IHDR(png, info, canvas.width(), canvas.height(), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_text text{};
  std::string key = "Title";
  std::string value = title;
  text.compression = PNG_TEXT_COMPRESSION_NONE;
  text.key = key.data();
  text.text = value.data();
  if (!title.empty()) png_set_text(png, info, &text, 1);
  png_write_info(png, info);
  for (int y = 0; y < canvas.height(); ++y) {
    auto* row = const_cast<png_bytep>(
        reinterpret_cast<const png_byte*>(canvas.pixels().data() + y * canvas.width()));
    png_write_row(png, row);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(fp.release()) != 0) throw io::IoError(partial.string() + ": cannot write");
  io::CommitPartial(file);
}

}  // namespace

void WritePreviewPng(const Frame& frame, const std::filesystem::path& file,
                     const PreviewOptions& options) {
  const int scale = std::max(1, options.panel_scale);
  const int pw = static_cast<int>(frame.width) / scale;
  const int ph = static_cast<int>(std::max<std::uint32_t>(frame.height, 1)) / scale;
  if (pw < 1 || ph < 1) throw io::IoError("preview: the frame is too small");
  const int gap = 4;
  Canvas canvas(3 * pw + 2 * gap, ph);
  for (int x = 0; x < canvas.width(); ++x) {
    for (int y = 0; y < canvas.height(); ++y) canvas.Set(x, y, {255, 255, 255});
  }

  // Intensity scale: the 99th percentile of valid intensities, log-compressed.
  std::vector<float> intensities;
  for (const PointXYZI& p : frame.points) {
    if (p.valid()) intensities.push_back(p.intensity);
  }
  double i_max = 1.0;
  if (!intensities.empty()) {
    const std::size_t k = intensities.size() * 99 / 100;
    std::nth_element(intensities.begin(), intensities.begin() + k, intensities.end());
    i_max = std::max(1e-6, static_cast<double>(intensities[k]));
  }

  // Range and intensity panels: the median-free block average of each scale×scale block.
  for (int by = 0; by < ph; ++by) {
    for (int bx = 0; bx < pw; ++bx) {
      double range_sum = 0.0;
      double intensity_sum = 0.0;
      int valid = 0;
      for (int dy = 0; dy < scale; ++dy) {
        for (int dx = 0; dx < scale; ++dx) {
          const PointXYZI& p = frame.at(static_cast<std::uint32_t>(by * scale + dy),
                                        static_cast<std::uint32_t>(bx * scale + dx));
          if (!p.valid()) continue;
          range_sum += std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
          intensity_sum += p.intensity;
          ++valid;
        }
      }
      if (valid == 0) {
        canvas.Set(bx, by, {0, 0, 0});
        canvas.Set(pw + gap + bx, by, {0, 0, 0});
        continue;
      }
      // Iso-range bands every 0.25 m make the shape readable (rings bend into an elbow, bulge
      // at a tee's opening).
      const double range = range_sum / valid;
      Rgb colour = Ramp(range / options.max_range_m);
      const double band = 0.6 + 0.4 * (std::fmod(range, 0.25) / 0.25);
      for (auto& channel : colour) channel = static_cast<std::uint8_t>(channel * band);
      canvas.Set(bx, by, colour);
      const double level =
          std::log1p(99.0 * std::clamp(intensity_sum / valid / i_max, 0.0, 1.0)) / std::log(100.0);
      const auto g = static_cast<std::uint8_t>(255.0 * level);
      canvas.Set(pw + gap + bx, by, {g, g, g});
    }
  }

  // Top view: camera X up the panel (0 at the bottom), Y to the right; all points in blue.
  const int x0 = 2 * (pw + gap);
  for (int x = 0; x < pw; ++x) {
    for (int y = 0; y < ph; ++y) canvas.Set(x0 + x, y, {20, 20, 28});
  }
  for (double m = 0.5; m < options.top_forward_m; m += 0.5) {  // grid line every 0.5 m
    const int y = ph - 1 - static_cast<int>(m / options.top_forward_m * ph);
    for (int x = 0; x < pw; x += 2) canvas.Set(x0 + x, y, {70, 70, 80});
  }
  for (const PointXYZI& p : frame.points) {
    if (!p.valid() || p.x < 0.0f || p.x > options.top_forward_m) continue;
    const double u = (p.y / options.top_half_width_m + 1.0) * 0.5;
    if (u < 0.0 || u >= 1.0) continue;
    const int x = static_cast<int>(u * pw);
    const int y = ph - 1 - static_cast<int>(p.x / options.top_forward_m * ph);
    canvas.Set(x0 + x, y, {70, 110, 170});
  }
  // The horizontal slice |Z| < 5 cm on top, in yellow: the wall outline at the lens height.
  for (const PointXYZI& p : frame.points) {
    if (!p.valid() || std::abs(p.z) > 0.05f || p.x < 0.0f || p.x > options.top_forward_m) continue;
    const double u = (p.y / options.top_half_width_m + 1.0) * 0.5;
    if (u < 0.0 || u >= 1.0) continue;
    const int x = static_cast<int>(u * pw);
    const int y = ph - 1 - static_cast<int>(p.x / options.top_forward_m * ph);
    canvas.Set(x0 + x, y, {255, 220, 40});
  }
  WritePng(canvas, file, options.caption);
}

}  // namespace etde::sim
