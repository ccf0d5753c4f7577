# format: files — the native .smk document, its journal, interchange formats, the text op log.
# The only library that sees generated Cap'n Proto types, JSON, PLY or image codecs.
set(CAPNPC_SRC_PREFIX ${PROJECT_SOURCE_DIR}/spec)
set(CAPNPC_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${CAPNPC_OUTPUT_DIR})
capnp_generate_cpp(SM_CAPNP_SOURCES SM_CAPNP_HEADERS ${PROJECT_SOURCE_DIR}/spec/scenemark.capnp)

add_library(sm_format STATIC
  atomic_file.cpp
  input_file.cpp
  buffered_writer.cpp
  ${SM_CAPNP_SOURCES}
  # -- native document file and journal --
  array_codec.cpp
  capnp_codec.cpp
  command_run.cpp
  container.cpp
  document_file.cpp
  document_store.cpp
  writer_lock.cpp
  dataset_files.cpp
  image_io.cpp
  journal.cpp
  merge_progress.cpp
  merge_resolutions.cpp
  vote_json.cpp
  report_json.cpp
  scene_folder.cpp
  trajectory.cpp
  verify.cpp
  # -- mesh interchange (PLY, OBJ) --
  mesh_io.cpp
  ply_binary.cpp
  # -- text op log (JSON lines) --
  oplog.cpp
  # -- ScanNet and SceneNN interchange, camera trajectories (spec/interop.md) --
  annotation_import.cpp
  camera_poses.cpp
  rgbd_sequence.cpp
  rgbd_frames.cpp
  image_codec.cpp
  rgbd_calibration.cpp
  json_dom.cpp
  label_png.cpp
  label_table.cpp
  label_specs.cpp
  labelled_ply.cpp
  scannet_files.cpp
  nyu40_classes.cpp
  scannet_export.cpp
  scannet_import.cpp
  scannet_kept.cpp
  scene_import.cpp
  scenenn_interop.cpp
  parent_folders.cpp
  staged_folder.cpp
  stored_sections.cpp
  # -- 2D masks of the frames (spec/frames2d.md) --
  frame_images.cpp
  mask_export.cpp
)
target_link_libraries(sm_format
  PUBLIC sm_model sm_ops
  PRIVATE CapnProto::capnp PkgConfig::ZSTD PkgConfig::XXHASH OpenMeshCore nlohmann_json::nlohmann_json Threads::Threads
          PNG::PNG JPEG::JPEG)
target_include_directories(sm_format PRIVATE ${CAPNPC_OUTPUT_DIR})
# SceneNN's XML (spec/interop.md); Debian 12's libpugixml-dev (scripts/install-deps.sh).
find_package(pugixml REQUIRED)
target_link_libraries(sm_format PRIVATE pugixml::pugixml)
sm_target_warnings(sm_format)
