#include "isocloud/scene/box_fitting.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace isocloud::scene {

namespace {

// A square of one face: the face is normal to `axis` at `level`; (u, v) are the other two axes.
struct FaceCell {
  double u0, u1, v0, v1;
};

struct Face {
  int axis;
  double at;
  int u, v;  // the other axes

  // x, y, z of the point (pu, pv) on the face.
  std::array<double, 3> point(double pu, double pv) const {
    std::array<double, 3> p{};
    p[static_cast<std::size_t>(axis)] = at;
    p[static_cast<std::size_t>(u)] = pu;
    p[static_cast<std::size_t>(v)] = pv;
    return p;
  }
};

// The cells the exclusion test keeps.
std::vector<FaceCell> kept(runtime::BoxEnclosure& enclose, const Face& face, const std::vector<FaceCell>& cells) {
  std::vector<isocloud_interval> side[3], out(cells.size());
  for (const FaceCell& c : cells) {
    std::array<isocloud_interval, 3> box{};
    box[static_cast<std::size_t>(face.axis)] = isocloud_iv_make(face.at, face.at);
    box[static_cast<std::size_t>(face.u)] = isocloud_iv_make(c.u0, c.u1);
    box[static_cast<std::size_t>(face.v)] = isocloud_iv_make(c.v0, c.v1);
    for (std::size_t a = 0; a < 3; ++a) side[a].push_back(box[a]);
  }
  enclose(cells.size(), side[0].data(), side[1].data(), side[2].data(), out.data(), nullptr);
  std::vector<FaceCell> result;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (runtime::may_hold_surface(out[i])) result.push_back(cells[i]);
  }
  return result;
}

// Whether f changes sign over the corners and centre of some cell.
bool changes_sign(const runtime::SurfaceFunctions& f, const Face& face, const std::vector<FaceCell>& cells) {
  constexpr int samples = 5;
  std::vector<double> coordinate[3];
  for (const FaceCell& c : cells) {
    const double us[samples] = {c.u0, c.u1, c.u0, c.u1, (c.u0 + c.u1) / 2};
    const double vs[samples] = {c.v0, c.v0, c.v1, c.v1, (c.v0 + c.v1) / 2};
    for (int k = 0; k < samples; ++k) {
      const std::array<double, 3> p = face.point(us[k], vs[k]);
      for (std::size_t a = 0; a < 3; ++a) coordinate[a].push_back(p[a]);
    }
  }
  std::vector<double> value(coordinate[0].size());
  f.batch(value.size(), coordinate[0].data(), coordinate[1].data(), coordinate[2].data(), value.data());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    bool negative = false, positive = false;
    for (std::size_t k = 0; k < samples; ++k) {
      const double s = value[i * samples + k];
      negative = negative || s <= 0;
      positive = positive || s >= 0;
    }
    if (negative && positive) return true;
  }
  return false;
}

bool face_crossed(const runtime::SurfaceFunctions& f, runtime::BoxEnclosure& enclose, const Face& face,
                  const runtime::Box& box, int levels) {
  const auto uu = static_cast<std::size_t>(face.u), vv = static_cast<std::size_t>(face.v);
  std::vector<FaceCell> cells = kept(enclose, face, {{box.lo[uu], box.hi[uu], box.lo[vv], box.hi[vv]}});
  for (int level = 0; level < levels && !cells.empty(); ++level) {
    std::vector<FaceCell> quarters;
    for (const FaceCell& c : cells) {
      const double um = (c.u0 + c.u1) / 2, vm = (c.v0 + c.v1) / 2;
      quarters.insert(quarters.end(), {{c.u0, um, c.v0, vm}, {um, c.u1, c.v0, vm}, {c.u0, um, vm, c.v1}, {um, c.u1, vm, c.v1}});
    }
    cells = kept(enclose, face, quarters);
  }
  return !cells.empty() && changes_sign(f, face, cells);
}

}  // namespace

bool reaches_boundary(const runtime::SurfaceFunctions& f, const runtime::Box& box, int levels) {
  runtime::BoxEnclosure enclose = f.make_enclosure();
  for (int axis = 0; axis < 3; ++axis) {
    for (const double at : {box.lo[static_cast<std::size_t>(axis)], box.hi[static_cast<std::size_t>(axis)]}) {
      const Face face{axis, at, (axis + 1) % 3, (axis + 2) % 3};
      if (face_crossed(f, enclose, face, box, levels)) return true;
    }
  }
  return false;
}

runtime::Box fitted_box(const runtime::SurfaceFunctions& f, runtime::Box box) {
  double growth = 1;
  while (growth < max_box_growth && reaches_boundary(f, box)) {
    const double step = std::min(box_growth, max_box_growth / growth);
    growth *= step;
    for (std::size_t a = 0; a < 3; ++a) {
      const double centre = (box.lo[a] + box.hi[a]) / 2, half = (box.hi[a] - box.lo[a]) / 2 * step;
      box.lo[a] = centre - half;
      box.hi[a] = centre + half;
    }
  }
  return box;
}

}  // namespace isocloud::scene
