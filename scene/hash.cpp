#include "isocloud/scene/hash.h"

#include <string>
#include <type_traits>

namespace isocloud::scene {

namespace {

// Folds values into one hash (the boost::hash_combine recipe).
class Hasher {
 public:
  template <class T>
  Hasher& operator<<(const T& value) {
    if constexpr (std::is_enum_v<T>) {
      mix(std::hash<std::underlying_type_t<T>>{}(static_cast<std::underlying_type_t<T>>(value)));
    } else {
      mix(std::hash<T>{}(value));
    }
    return *this;
  }
  template <class T, std::size_t N>
  Hasher& operator<<(const std::array<T, N>& values) {
    for (const T& v : values) *this << v;
    return *this;
  }
  template <class T>
  Hasher& operator<<(const std::vector<T>& values) {
    *this << values.size();
    for (const T& v : values) *this << v;
    return *this;
  }
  template <class T>
  Hasher& operator<<(const std::optional<T>& value) {
    *this << value.has_value();
    if (value) *this << *value;
    return *this;
  }
  template <class A, class B>
  Hasher& operator<<(const std::pair<A, B>& value) {
    return *this << value.first << value.second;
  }
  Hasher& operator<<(const Expression& e) { return *this << e.origin << e.text; }
  Hasher& operator<<(const SurfaceSource& s) { return *this << s.formula << s.defines; }
  Hasher& operator<<(const runtime::Box& b) { return *this << b.lo << b.hi; }
  Hasher& operator<<(const runtime::HalfSpace& h) { return *this << h.normal << h.offset; }
  Hasher& operator<<(const render::Rgb& c) { return *this << c.r << c.g << c.b; }
  Hasher& operator<<(const Contour& c) { return *this << c.field << c.levels << c.every << c.space << c.width << c.color; }

  std::size_t value() const { return seed_; }

 private:
  void mix(std::size_t h) { seed_ ^= h + 0x9e3779b97f4a7c15ULL + (seed_ << 6) + (seed_ >> 2); }
  std::size_t seed_ = 0;
};

}  // namespace

std::size_t hash_value(const SurfaceSource& s) { return (Hasher() << s).value(); }

std::size_t hash_value(const Scene& s) {
  return (Hasher() << s.surfaces << s.curves << s.box << s.color_by << s.color_range << s.clip << s.clip_box << s.shown << s.explode
                   << s.contours)
      .value();
}

std::size_t hash_value(const Run& r) {
  return (Hasher() << r.depth << r.test << r.prune << r.render_point << r.closeness << r.max_points << r.backend << r.region << r.half_spaces).value();
}

std::size_t hash_value(const View& v) {
  return (Hasher() << v.width << v.height << v.direction << v.look_from << v.look_at << v.orthographic << v.fov << v.distance
                   << v.framing << v.antialias << v.splat << v.front << v.back << v.singular << v.curve << v.background << v.show_front << v.show_back
                   << v.renderer << v.eps)
      .value();
}

}  // namespace isocloud::scene
