include(/usr/lib/cmake/doctest/doctest.cmake OPTIONAL RESULT_VARIABLE SM_DOCTEST_CMAKE)

add_library(sm_test_support STATIC support/scenes.cpp support/random_edits.cpp support/random_annotator.cpp
            support/run_command.cpp)
target_include_directories(sm_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sm_test_support PUBLIC sm_ops)
sm_target_warnings(sm_test_support)

# One doctest executable per source folder; every TEST_CASE becomes its own ctest test.
function(sm_test_suite name)
  add_executable(${name} support/doctest_main.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE sm_test_support doctest::doctest)
  sm_target_warnings(${name})
  # SM_SUITE_PROPERTIES: more ctest properties for every test of the suite (set by the caller).
  doctest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                         PROPERTIES ENVIRONMENT "SM_SOURCE_DIR=${PROJECT_SOURCE_DIR}" ${SM_SUITE_PROPERTIES})
endfunction()

sm_test_suite(sm_model_tests
  model/test_mesh.cpp
  model/test_segmentation.cpp
  model/test_document.cpp
  model/test_mask.cpp
  model/test_ids.cpp
)
sm_test_suite(sm_ops_tests
  ops/test_validation.cpp
  ops/test_inverse.cpp
  ops/test_change.cpp
  ops/test_history.cpp
  ops/test_history_property.cpp
  ops/test_history_points.cpp
  ops/test_generate.cpp
  ops/test_refine.cpp
  ops/test_stroke_command.cpp
  ops/test_label_colors.cpp
  ops/test_region_palette.cpp
  ops/test_void_evaluation.cpp
  ops/test_merge.cpp
  ops/test_merge_resolve.cpp
  ops/test_region_lookup.cpp
)

sm_test_suite(sm_format_tests
  format/test_atomic_file.cpp
  # -- native document file and journal --
  format/test_document_file.cpp
  format/test_deferred_mesh.cpp
  format/test_crash.cpp
  format/test_journal.cpp
  format/test_hostile_documents.cpp
  support/crafted_documents.cpp
  format/test_trajectory.cpp
  # -- mesh interchange (PLY, OBJ) --
  format/test_mesh_io.cpp
  # -- text op log (JSON lines) --
  format/test_oplog.cpp
  # -- ScanNet and SceneNN interchange, camera trajectories --
  format/test_camera_poses.cpp
  format/test_label_table.cpp
  format/test_scannet_interop.cpp
  format/test_scenenn_interop.cpp
  # -- image files (PNG, JPEG, PGM) --
  format/test_image_codec.cpp
  format/test_truth_masks.cpp
  # -- hostile input files: FIFOs, OBJ without vertices, out-of-range doubles (issue 23) --
  format/test_hostile_inputs.cpp
)
target_link_libraries(sm_format_tests PRIVATE sm_format PkgConfig::ZSTD PkgConfig::XXHASH)
add_executable(sm_crash_worker format/crash_worker.cpp)
target_link_libraries(sm_crash_worker PRIVATE sm_test_support sm_format)
sm_target_warnings(sm_crash_worker)
target_compile_definitions(sm_format_tests PRIVATE SM_CRASH_WORKER="$<TARGET_FILE:sm_crash_worker>")
add_dependencies(sm_format_tests sm_crash_worker)

# -- object search (paper §7) --
sm_test_suite(sm_search_tests
  algorithms/test_object_search.cpp
  ops/test_object_search.cpp
  ops/test_search_real_scan.cpp
)
target_link_libraries(sm_search_tests PRIVATE sm_format)

sm_test_suite(sm_cli_tests cli/test_cli.cpp cli/test_cli_interop.cpp cli/test_cli_reconstruct.cpp cli/test_cli_search.cpp
  cli/test_cli_behaviour.cpp cli/test_cli_hostile.cpp support/crafted_documents.cpp cli/test_cli_hardening.cpp
  cli/test_cli_merge.cpp)
target_link_libraries(sm_cli_tests PRIVATE sm_format nlohmann_json::nlohmann_json PkgConfig::ZSTD PkgConfig::XXHASH)
target_compile_definitions(sm_cli_tests PRIVATE SM_CLI_PATH="$<TARGET_FILE:scenemark>")
add_dependencies(sm_cli_tests scenemark)

sm_test_suite(sm_algorithms_tests
  algorithms/test_rasterize.cpp
  algorithms/test_page_memory.cpp
  algorithms/test_marching_cubes.cpp
  algorithms/test_scene_generator.cpp
  # -- automatic 3D segmentation and OCE --
  algorithms/test_vertex_normals.cpp
  algorithms/test_graph_segmentation.cpp
  algorithms/test_mrf_grouping.cpp
  algorithms/test_oce.cpp
  algorithms/test_segmentation_quality.cpp
)
target_link_libraries(sm_algorithms_tests PRIVATE sm_algorithms sm_format nlohmann_json::nlohmann_json)

# The app's pieces that need no window (tests/app/test_vertex_color_cache.cpp), built from the
# app's own sources.
sm_test_suite(sm_app_unit_tests app/test_vertex_color_cache.cpp app/test_label_keys.cpp
              ${PROJECT_SOURCE_DIR}/app/vertex_color_cache.cpp ${PROJECT_SOURCE_DIR}/app/label_keys.cpp)
target_link_libraries(sm_app_unit_tests PRIVATE sm_ops)

# The desktop app under Xvfb (tests/app): real input events, then the documents it leaves.
if(SM_BUILD_APP)
  add_library(sm_app_test_support STATIC app/virtual_display.cpp)
  target_include_directories(sm_app_test_support PUBLIC ${PROJECT_SOURCE_DIR})
  sm_target_warnings(sm_app_test_support)
  # Alone: an input-event test whose app starves for CPU beside another suite misses its
  # deadlines (APP-1 failed that way under ctest -j2, and passes alone).
  set(SM_SUITE_PROPERTIES RUN_SERIAL TRUE)
  sm_test_suite(sm_app_tests app/test_app.cpp app/test_app_panels.cpp app/test_app_annotator.cpp)
  unset(SM_SUITE_PROPERTIES)
  target_link_libraries(sm_app_tests PRIVATE sm_format sm_app_test_support)
  target_compile_definitions(sm_app_tests PRIVATE SM_CLI_PATH="$<TARGET_FILE:scenemark>"
                                                  SM_APP_PATH="$<TARGET_FILE:scenemark-app>")
  add_dependencies(sm_app_tests scenemark scenemark-app)
endif()

# Reconstruction (spec/reconstruction.md): one pipeline stage across algorithms, ops and format,
# checked against generated scenes and the real sequences of ../shared/data.
sm_test_suite(sm_reconstruction_tests
  algorithms/test_tsdf_volume.cpp
  ops/test_reconstruct.cpp
  format/test_rgbd_sequence.cpp
  format/test_rgbd_calibration.cpp
  ops/test_correspondences.cpp
  ops/test_refine_poses.cpp
)
target_link_libraries(sm_reconstruction_tests PRIVATE sm_format)

# Architecture: each folder includes only what DESIGN.md's dependency graph allows.
add_test(NAME architecture.folders_include_only_what_the_dependency_graph_allows
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
# Every test name is one ctest test: no ';' in a TEST_CASE name (check_test_names.cmake says why).
add_test(NAME tests.no_test_name_holds_a_semicolon
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.cmake)

if(SM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(SM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Whole datasets (spec/dataset.md): plans, the local runner, Slurm (a single-node cluster the
# test starts itself when it runs as root with munge and slurm-wlm installed).
sm_test_suite(sm_dataset_tests dataset/test_dataset_run.cpp dataset/test_task_workers.cpp dataset/test_dataset_project.cpp dataset/test_dataset_reconstruct.cpp dataset/test_dataset_slurm.cpp)
target_link_libraries(sm_dataset_tests PRIVATE sm_dataset sm_format)
target_compile_definitions(sm_dataset_tests PRIVATE SM_CLI_PATH="$<TARGET_FILE:scenemark>"
                           SM_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}")
add_dependencies(sm_dataset_tests scenemark)
# 2D segmentation of the frames (spec/frames2d.md): projection, contour alignment, masks, 2D OCE.
sm_test_suite(sm_frames_tests
  frames/test_contour_trace.cpp
  frames/test_contour_alignment_dp.cpp
  frames/test_contour_alignment.cpp
  frames/test_project_masks.cpp
  frames/test_supported_changes.cpp
  frames/test_alignment_measure.cpp
)
sm_test_suite(sm_frames_cli_tests cli/test_cli_frames2d.cpp cli/test_cli_real_photos.cpp)
target_link_libraries(sm_frames_cli_tests PRIVATE sm_format nlohmann_json::nlohmann_json)
target_compile_definitions(sm_frames_cli_tests PRIVATE SM_CLI_PATH="$<TARGET_FILE:scenemark>")
add_dependencies(sm_frames_cli_tests scenemark)

# The documentation is a test (spec/docs.md): every shell block of the walk-through and the README
# runs with the built binary, and the figures they quote are checked. After a change to an
# algorithm's results: scripts/doc_test.py --update (DOC-3).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  foreach(doc walkthrough:docs/walkthrough.md readme:README.md)
    string(REPLACE ":" ";" doc "${doc}")
    list(GET doc 0 name)
    list(GET doc 1 file)
    add_test(NAME docs.${name} COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/doc_test.py
             --binary $<TARGET_FILE:scenemark> ${PROJECT_SOURCE_DIR}/${file})
    set_tests_properties(docs.${name} PROPERTIES TIMEOUT 600)
  endforeach()
  # The runner itself: a wrong figure fails, --update fixes it, a misspelt flag in a not-run block fails.
  add_test(NAME docs.runner_reports_and_updates_figures
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_doc_runner.sh ${PROJECT_SOURCE_DIR}/scripts/doc_test.py
                   $<TARGET_FILE:scenemark>)
endif()

# The Python module (python/, docs/python.md): its pytest suite, one ctest per file, run with the
# interpreter the module was built for; and the pip install of the source tree into a venv.
if(SM_BUILD_PYTHON)
  foreach(suite document edit errors pipeline docs)
    add_test(NAME python.${suite}
             COMMAND ${SM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py)
    set_tests_properties(python.${suite} PROPERTIES ENVIRONMENT
                         "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SCENEMARK_CLI=$<TARGET_FILE:scenemark>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  add_test(NAME python.pip_installs_the_source_tree_into_a_venv_offline
           COMMAND ${PROJECT_SOURCE_DIR}/python/pip_install_check.sh ${SM_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(python.pip_installs_the_source_tree_into_a_venv_offline PROPERTIES RUN_SERIAL TRUE)
endif()
