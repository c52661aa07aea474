// Points transformed into the straight-pipe coordinate system (SCS), with point skipping (§5).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace etde {

struct ScsPoint {
  float x = 0.0f;  // along the pipe axis, metres from the camera's projection on the axis
  float y = 0.0f;  // right
  float z = 0.0f;  // toward gravity
  float intensity = 0.0f;
};
static_assert(sizeof(ScsPoint) == 16);

// A bounded list of SCS points. Capacity is fixed at construction (Reserve), so filling it
// every frame never allocates; Push beyond capacity is refused and counted in `dropped`.
class ScsCloud {
 public:
  ScsCloud() = default;
  explicit ScsCloud(std::size_t capacity) { Reserve(capacity); }

  void Reserve(std::size_t capacity) { points_.reserve(capacity); }
  void Clear() {
    points_.clear();
    dropped_ = 0;
  }
  bool Push(const ScsPoint& p) {
    if (points_.size() == points_.capacity()) {
      ++dropped_;
      return false;
    }
    points_.push_back(p);
    return true;
  }
  std::size_t size() const { return points_.size(); }
  std::size_t capacity() const { return points_.capacity(); }
  std::size_t dropped() const { return dropped_; }
  bool empty() const { return points_.empty(); }
  const ScsPoint& operator[](std::size_t i) const { return points_[i]; }
  const ScsPoint* begin() const { return points_.data(); }
  const ScsPoint* end() const { return points_.data() + points_.size(); }
  const ScsPoint* data() const { return points_.data(); }

 private:
  std::vector<ScsPoint> points_;
  std::size_t dropped_ = 0;
};

}  // namespace etde
