# libFuzzer targets over the readers of untrusted files (scripts/fuzz.sh runs them). Configured
# only with SM_BUILD_FUZZERS=ON, which requires Clang and instruments our libraries (top level).
function(sm_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE sm_format ${ARGN})
  target_compile_options(${name} PRIVATE ${SM_SANITIZE_COMPILE_OPTIONS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  sm_target_warnings(${name})
endfunction()

sm_fuzz_target(fuzz_document)
sm_fuzz_target(fuzz_journal PkgConfig::ZSTD PkgConfig::XXHASH)  # its mutator re-frames records
sm_fuzz_target(fuzz_oplog)
sm_fuzz_target(fuzz_ply)
sm_fuzz_target(fuzz_interop)
sm_fuzz_target(fuzz_inputs)  # OBJ, trajectories, intrinsics, dataset plans: the other named inputs

# Writes the seed corpora: sm_fuzz_make_corpus <dir> → <dir>/<target>/.
add_executable(sm_fuzz_make_corpus make_corpus.cpp)
target_link_libraries(sm_fuzz_make_corpus PRIVATE sm_format sm_test_support)
target_compile_options(sm_fuzz_make_corpus PRIVATE ${SM_SANITIZE_COMPILE_OPTIONS})
sm_target_warnings(sm_fuzz_make_corpus)

add_custom_target(sm_fuzzers DEPENDS fuzz_document fuzz_journal fuzz_oplog fuzz_ply fuzz_interop fuzz_inputs sm_fuzz_make_corpus)
