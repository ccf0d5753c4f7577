# app: scenemark-app, the desktop annotation tool (paper §6). Thin like the CLI: it shows the
# document and turns gestures into ops commands; it links ops and format only (DESIGN.md).
find_package(wxWidgets 3.2 REQUIRED COMPONENTS gl core base)
include(${wxWidgets_USE_FILE})
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

add_executable(scenemark-app
  main.cpp
  app_options.cpp
  background_job.cpp
  change_meta.cpp
  coverage.cpp
  document_preload.cpp
  document_session.cpp
  error_dialog.cpp
  frame_panel.cpp
  gl_program.cpp
  history_panel.cpp
  label_keys.cpp
  label_panel.cpp
  main_frame.cpp
  main_frame_menus.cpp
  mesh_lod.cpp
  orbit_camera.cpp
  refine_tools.cpp
  scene_renderer.cpp
  scene_view.cpp
  search_panel.cpp
  segment_dialog.cpp
  segment_task.cpp
  self_test.cpp
  bench_mode.cpp
  stroke_picker.cpp
  vertex_color_cache.cpp
  view_bar.cpp
)
target_include_directories(scenemark-app PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(scenemark-app PRIVATE sm_ops sm_format ${wxWidgets_LIBRARIES} OpenGL::OpenGL PkgConfig::EPOXY)
sm_target_warnings(scenemark-app)
