find_package(doctest REQUIRED)
find_package(Threads REQUIRED)

# Real meshes from ../shared/meshes (never committed); tests skip with a message when absent.
set(LRC_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/meshes" CACHE PATH "Folder of the shared test meshes")

add_library(lrc_test_support STATIC support/test_main.cpp support/test_support.cpp support/cli_run.cpp
  support/counting_allocator.cpp)
if(LRC_BUILD_OFFLINE)
  target_sources(lrc_test_support PRIVATE support/pose_harness.cpp)
  target_link_libraries(lrc_test_support PUBLIC lrc::offline)
endif()
target_include_directories(lrc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lrc_test_support PUBLIC doctest::doctest lrc::runtime lrc_warnings)
target_compile_definitions(lrc_test_support PUBLIC
  LRC_SHARED_MESHES="${LRC_SHARED_MESHES}" LRC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  LRC_BINARY_DIR="${PROJECT_BINARY_DIR}" LRC_PROJECT_VERSION="${PROJECT_VERSION}")

# The golden asset's pinned pose (runtime only: paths, the pinned edit, the pose file).
add_library(lrc_golden_pose STATIC support/golden_pose.cpp)
target_link_libraries(lrc_golden_pose PUBLIC lrc_test_support)

# Runtime tests link only the runtime (plus the offline baker to make assets when offline is built).
file(GLOB runtime_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.cpp)
file(GLOB offline_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/offline/*.cpp)
if(LRC_BUILD_OFFLINE)
  # The golden asset's recipe, shared by its test and by lrc_regenerate_golden: the
  # separate, explicit step that rewrites tests/data (never run by ctest).
  add_library(lrc_golden_bar STATIC support/golden_bar.cpp)
  target_include_directories(lrc_golden_bar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lrc_golden_bar PUBLIC lrc_golden_pose lrc::offline lrc::runtime lrc_warnings)
  target_compile_definitions(lrc_golden_bar PUBLIC LRC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_executable(lrc_regenerate_golden tools/regenerate_golden.cpp)
  target_link_libraries(lrc_regenerate_golden PRIVATE lrc_golden_bar lrc_tool_support)
  # Writes tests/data/split-bar-v1.lrc, the thread tests' three-ROI fixture (never run by ctest).
  add_executable(lrc_make_split_bar tools/make_split_bar.cpp)
  target_link_libraries(lrc_make_split_bar PRIVATE lrc_golden_bar lrc_tool_support)

  add_executable(lrc_tests ${runtime_tests} ${offline_tests})
  find_package(TinyGLTF REQUIRED)  # an independent reader for the glTF export's tests
  target_link_libraries(lrc_tests PRIVATE lrc_test_support lrc_golden_bar lrc::offline lrc_tool_support TinyGLTF::TinyGLTF)
  # offline/src and runtime/src: unit tests of internals (import_common.hpp; the runtime's
  # polar decomposition in mat3.hpp and its per-frame solve guard in solve_guard.hpp).
  # Everything else is tested through the public headers.
  target_include_directories(lrc_tests PRIVATE ${PROJECT_SOURCE_DIR}/offline/src ${PROJECT_SOURCE_DIR}/runtime/src)
  add_test(NAME lrc_tests COMMAND lrc_tests --no-intro=true --force-colors=false)
  set_tests_properties(lrc_tests PROPERTIES ENVIRONMENT "LRC_BUILD_DIR=${PROJECT_BINARY_DIR}")
  # The assimp test models as an importer corpus (tests/corpus/assimp_corpus.sh); skipped without them.
  add_test(NAME lrc_assimp_corpus COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/corpus/assimp_corpus.sh
    $<TARGET_FILE:lrc-bake> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/assimp-corpus.txt)
  set_tests_properties(lrc_assimp_corpus PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# Tests that need only the runtime and tests/data, so every build runs them, the
# aarch64 and armhf cross builds under qemu-user included (scripts/cross-arm.sh): the
# golden asset posed to its pinned x86 positions, the solve kernel against double.
# runtime/src: the kernel's header (cholesky_solve.hpp).
file(GLOB portable_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/portable/*.cpp)
add_executable(lrc_portable_tests ${portable_tests})
target_link_libraries(lrc_portable_tests PRIVATE lrc_golden_pose)
target_include_directories(lrc_portable_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
add_test(NAME lrc_portable_tests COMMAND lrc_portable_tests --no-intro=true --force-colors=false)

# Concurrent PoseJobs on one shared asset. Runtime only (it poses the committed
# golden asset), so scripts/tsan.sh can build just this under ThreadSanitizer.
file(GLOB thread_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/threads/*.cpp)
add_executable(lrc_thread_tests ${thread_tests})
target_link_libraries(lrc_thread_tests PRIVATE lrc_test_support Threads::Threads)
add_test(NAME lrc_thread_tests COMMAND lrc_thread_tests --no-intro=true --force-colors=false)

file(GLOB demo_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/demo/*.cmake)
foreach(t ${demo_tests})
  include(${t})
endforeach()
