// Pictures of triangle meshes (runtime/mesh.h), drawn by a software
// rasteriser with the camera and the lights of the point renderer, so that a
// mesh and a cloud of the same surface in the same box show side by side:
// faces z-buffered and lit two-sided, their edges drawn thin and dark so that
// the mesh's structure shows, polylines, crossing edges and isolated points
// drawn over them.
#pragma once

#include "isocloud/render/camera.h"
#include "isocloud/render/color.h"
#include "isocloud/render/image.h"
#include "isocloud/render/shading.h"
#include "isocloud/runtime/mesh.h"

namespace isocloud::render {

inline constexpr int max_mesh_supersample = 8;

struct MeshImageOptions {
  ViewOptions view;  // direction, perspective and image size; view.framing is not read: `box` is framed
  runtime::Box box;  // what the camera frames, as Camera takes it (framed_box below gives the point renderer's)
  Shading shading;   // faces' front and back colours, lights and background, as the point renderer's
  // Triangle edges, mixed over the faces: widths are in pixels of the
  // picture. An edge fades out as it shrinks from edge_fade_to to
  // edge_fade_from pixels long, so that a mesh too fine to show its edges
  // shows its faces instead of a dark smear.
  Rgb edge = parse_color("#2a2118");
  double edge_width = 1, edge_opacity = 0.75;
  double edge_fade_from = 3, edge_fade_to = 8;
  Rgb line = parse_color("#8b0000");  // polylines (MeshEdgeKind::Line), unlit
  double line_width = 2;
  Rgb crossing = parse_color("crimson");  // edges where sheets cross, unlit
  double crossing_width = 3;
  Rgb point = parse_color("#8b0000");  // isolated points, discs
  double point_diameter = 5;
  int supersample = 2;  // samples per pixel side, box-filtered: antialiasing
  int threads = 0;      // 0: all cores
};

// The picture of `mesh`, its size view.width x view.height; the depth plane
// holds each pixel's nearest sample. Throws std::invalid_argument for a
// supersampling outside [1, max_mesh_supersample], a negative or non-finite
// width, an index past the mesh's vertices, or a view the camera refuses.
Image draw_mesh(const runtime::MeshBuffer& mesh, const MeshImageOptions& options);

// The box that framed_box(Drawing, framing) gives for the cloud of the same
// surface made at `depth` in `engine_box`: for Framing::Points the bounding
// box of the finite vertices, grown by half a node's side (the cloud's points
// stand for nodes), or the engine box where there is none; for Framing::Box
// the engine box.
runtime::Box framed_box(const runtime::MeshBuffer& mesh, const runtime::Box& engine_box, int depth, Framing framing);

}  // namespace isocloud::render
