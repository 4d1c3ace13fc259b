// Turning a frame buffer into colours: two-sided Phong with lights fixed to
// the camera, singular points unlit, cut points grey, and the field's
// diverging colours.
#pragma once

#include <array>
#include <vector>

#include "isocloud/render/camera.h"
#include "isocloud/render/color.h"
#include "isocloud/render/drawing.h"
#include "isocloud/render/frame_buffer.h"
#include "isocloud/render/image.h"

namespace isocloud::render {

// A light in camera space: x to the right, y up, z towards the viewer.
struct Light {
  std::array<double, 3> direction;
  double intensity = 1;
};

struct Shading {
  Rgb front = parse_color("gold");
  Rgb back = parse_color("steelblue");  // where the normal faces away from the viewer
  Rgb singular = parse_color("crimson");  // points whose normal is undefined, drawn unlit
  Rgb cut = parse_color("grey");          // points on a clipping surface
  Rgb curve = parse_color("black");       // points of curves between surfaces, drawn unlit
  Rgb background = parse_color("white");
  // The other surfaces' sides (object > 0), so a second shown surface stands apart from the first.
  Rgb other_front = parse_color("#c4ecf2");  // pale cyan
  Rgb other_back = parse_color("#8cb4c4");
  std::vector<Rgb> contours;  // the colour of each contour line (FrameBuffer::contour), drawn unlit
  double ambient = 0.22, diffuse = 0.78, specular = 0.3, shininess = 40;
  std::vector<Light> lights = {{{-0.4, 0.6, 0.7}, 0.85}, {{0.6, -0.2, 0.5}, 0.35}};
};

// The light model that add_shaded lights points by, for other pictures to be
// lit alike (render/mesh_image.h): Phong, the lights turned with the camera.
class Lighting {
 public:
  Lighting(const Shading& shading, const Camera& camera);
  // `base` lit at a point of unit normal n, seen along v (the unit vector
  // towards the eye); a two-sided caller turns n towards the eye first.
  Rgb lit(const Rgb& base, const glm::dvec3& n, const glm::dvec3& v) const;

 private:
  struct WorldLight {
    glm::dvec3 direction;
    double intensity;
  };
  double ambient_, diffuse_, specular_, shininess_;
  std::vector<WorldLight> lights_;
};

// Adds the colour of each drawn pixel of `frame`, as `camera` sees it, to
// `image`'s colour, and 1 to its coverage (alpha); empty pixels are left as
// they are. A pixel's mark and field value are those of its source point
// in `drawing`; the field colours only the first surface (object 0), and
// the other surfaces take the other colours. `image` has the frame's size. Runs on the calling task
// arena's threads.
void add_shaded(const FrameBuffer& frame, const Drawing& drawing, const Shading& shading, const Camera& camera,
                Image& image);

}  // namespace isocloud::render
