#include "isocloud/render/shading.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

namespace isocloud::render {

namespace {

glm::dvec3 vec(const float* v) { return {v[0], v[1], v[2]}; }

class Shader {
 public:
  Shader(const FrameBuffer& frame, const Drawing& drawing, const Shading& shading, const Camera& camera)
      : frame_(frame), drawing_(drawing), shading_(shading), camera_(camera), lighting_(shading, camera) {}

  // Phong shading, two-sided: a normal facing away is turned round and the
  // back colour used. Singular points have no normal and are drawn unlit.
  Rgb shade(std::size_t at) const {
    const Shading& s = shading_;
    if (!frame_.contour.empty() && frame_.contour[at] != 0) return s.contours[frame_.contour[at] - 1U];
    const std::uint32_t i = frame_.source(at);
    const runtime::CloudPoint& point = drawing_.points[i];
    glm::dvec3 n = vec(point.normal);
    if ((point.flags & runtime::Singular) != 0 || glm::dot(n, n) == 0) return s.singular;
    if (point.kind == runtime::ObjectKind::Curve) return s.curve;  // a curve has no normal to light it by
    const glm::dvec3 v = camera_.towards_eye(vec(point.position));
    const bool facing = glm::dot(n, v) >= 0;
    if (!facing) n = -n;
    return lighting_.lit(base_colour(i, point.object, facing), n, v);
  }

 private:
  Rgb base_colour(std::size_t i, std::uint8_t object, bool facing) const {
    if (!drawing_.marks.empty() && drawing_.marks[i] == Mark::Cut) return shading_.cut;
    if (object > 0) return facing ? shading_.other_front : shading_.other_back;
    if (!drawing_.field.empty()) return diverging(drawing_.field[i] / drawing_.field_range);
    return facing ? shading_.front : shading_.back;
  }

  const FrameBuffer& frame_;
  const Drawing& drawing_;
  const Shading& shading_;
  const Camera& camera_;
  Lighting lighting_;
};

}  // namespace

Lighting::Lighting(const Shading& shading, const Camera& camera)
    : ambient_(shading.ambient), diffuse_(shading.diffuse), specular_(shading.specular), shininess_(shading.shininess) {
  for (const Light& light : shading.lights) {
    const glm::dvec3 d = light.direction[0] * camera.right() + light.direction[1] * camera.up() - light.direction[2] * camera.forward();
    lights_.push_back({glm::normalize(d), light.intensity});
  }
}

Rgb Lighting::lit(const Rgb& base, const glm::dvec3& n, const glm::dvec3& v) const {
  double diffuse = 0, specular = 0;
  for (const WorldLight& light : lights_) {
    const double lambert = glm::dot(n, light.direction);
    if (lambert <= 0) continue;
    diffuse += light.intensity * lambert;
    const glm::dvec3 reflected = 2 * lambert * n - light.direction;
    specular += light.intensity * std::pow(std::max(0.0, glm::dot(reflected, v)), shininess_);
  }
  const auto channel = [&](float c) { return static_cast<float>(std::min(1.0, c * (ambient_ + diffuse_ * diffuse) + specular_ * specular)); };
  return {channel(base.r), channel(base.g), channel(base.b)};
}

void add_shaded(const FrameBuffer& frame, const Drawing& drawing, const Shading& shading, const Camera& camera,
                Image& image) {
  const Shader shader(frame, drawing, shading, camera);
  tbb::parallel_for(0, frame.height, [&](int y) {
    for (int x = 0; x < frame.width; ++x) {
      const std::size_t at = frame.index(x, y);
      if (frame.empty_at(at)) continue;
      const Rgb c = shader.shade(at);
      float* px = image.pixel(x, y);
      px[0] += c.r;
      px[1] += c.g;
      px[2] += c.b;
      px[3] += 1.0F;
    }
  });
}

}  // namespace isocloud::render
