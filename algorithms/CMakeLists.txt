# algorithms: pure numerics over arrays. Nothing of ours; Eigen, OpenCV, Ceres, OpenMesh.
add_library(sm_algorithms STATIC
  # -- rendering --
  camera_path.cpp
  legend.cpp
  contact_sheet.cpp
  rasterize.cpp
  shade.cpp
  view_camera.cpp
  # -- meshing and the synthetic scene generator --
  marching_cubes.cpp
  tsdf_volume.cpp
  median_vertex_colors.cpp
  frame_correspondence.cpp
  color_map_optimization.cpp
  page_memory.cpp
  scene_furnish.cpp
  scene_generator.cpp
  scene_layout.cpp
  scene_models.cpp
  scene_sdf.cpp
  scene_texture.cpp
  photo_clutter.cpp
  # -- automatic 3D segmentation and its evaluation --
  vertex_normals.cpp
  graph_segmentation.cpp
  mrf_grouping.cpp
  nearest_vertex.cpp
  oce.cpp
  fleiss_kappa.cpp
  segmentation_quality.cpp
  # -- object search --
  linear_assignment.cpp
  object_search.cpp
  principal_frame.cpp
  rigid_alignment.cpp
  shape_context.cpp
  shape_match.cpp
  shape_verification.cpp
  surface_samples.cpp
  # -- 2D segmentation of the frames (spec/frames2d.md) --
  project_labels.cpp
  projection_filters.cpp
  contour_trace.cpp
  canny_edges.cpp
  orientation_histogram.cpp
  contour_alignment_dp.cpp
  contour_alignment.cpp
  polygon_fill.cpp
  photo_edges.cpp
  label_boundaries.cpp
  supported_changes.cpp
  alignment_measure.cpp
)
target_include_directories(sm_algorithms PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sm_algorithms PUBLIC Eigen3::Eigen ${OpenCV_LIBS} TBB::tbb)
target_link_libraries(sm_algorithms PRIVATE Ceres::ceres)  # color_map_optimization (Zhou & Koltun 2014)
sm_target_warnings(sm_algorithms)
# scannet mode reproduces the Segmentator's float arithmetic bit for bit: no fused multiply-adds.
set_source_files_properties(vertex_normals.cpp graph_segmentation.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
