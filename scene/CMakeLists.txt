find_package(TBB CONFIG REQUIRED)
isocloud_layer(scene
  SOURCES scene.cpp hash.cpp session.cpp point_fields.cpp exploded.cpp contour_nodes.cpp contour_levels.cpp
          box_fitting.cpp ray_frames.cpp session_raycast.cpp session_mesh.cpp
  DEPENDS isocloud::render isocloud::runtime isocloud::codegen isocloud::parser isocloud::ir
  PRIVATE_DEPENDS TBB::tbb
  INTERNAL_HEADERS exploded.h ray_frames.h session_state.h)
