find_package(TBB CONFIG REQUIRED)
isocloud_layer(runtime
  SOURCES engine.cpp octree_worker.cpp plot_block.cpp implicit_set.cpp set_exclusion.cpp
    curve_projection.cpp plot_quandaries.cpp quandary_search.cpp singular_points.cpp large_allocator.cpp point_arena.cpp cloud_assembly.cpp centroids.cpp normals.cpp surface_compiler.cpp ply_writer.cpp
    mesher.cpp mesh_faces.cpp mesh_cells.cpp quadratic_error.cpp mesh_lines.cpp mesh_tubes.cpp mesh_files.cpp
  DEPENDS isocloud::codegen isocloud::ir
  PRIVATE_DEPENDS TBB::tbb
  INTERNAL_HEADERS cloud_assembly.h lanes.h octree_worker.h plot_block.h point_arena.h quandary_search.h set_exclusion.h
    singular_points.h slab_mesher.h mesh_cells.h mesh_lines.h mesh_tubes.h quadratic_error.h vec3.h union_find.h)
