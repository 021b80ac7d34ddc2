# Benchmarks (not tests): the runtime's per-frame job beside the paper's two-factor
# pipeline solved with Eigen on the same ROI, and the solve's bytes-read bound.
add_executable(lrc-bench-pose bench_pose.cpp)
target_link_libraries(lrc-bench-pose PRIVATE lrc::offline lrc_tool_support lrc_warnings)
# runtime/src: the bench times the solve stages (cholesky_solve.hpp) on the asset internals
# (asset_impl.hpp) directly; the only target that reads the runtime's private headers.
target_include_directories(lrc-bench-pose PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)

# Shape interpolation: Morph::at beside both systems solved from scratch with Eigen.
add_executable(lrc-bench-morph bench_morph.cpp)
target_link_libraries(lrc-bench-morph PRIVATE lrc::offline lrc_tool_support lrc_warnings)

# As-rigid-as-possible refinement beside CGAL's Surface_mesh_deformation (ARAP, 10
# iterations) on the same ROIs. CGAL (Debian: libcgal-dev, header-only) is a
# bench-only dependency: without it the bench still runs, without the CGAL rows.
find_package(TinyGLTF REQUIRED)  # the bench reads cesium-man's skin weights itself
find_package(CGAL QUIET)
add_executable(lrc-bench-arap bench_arap.cpp)
target_link_libraries(lrc-bench-arap PRIVATE lrc::offline lrc_tool_support TinyGLTF::TinyGLTF lrc_warnings)
if(CGAL_FOUND)
  target_link_libraries(lrc-bench-arap PRIVATE CGAL::CGAL)
  target_compile_definitions(lrc-bench-arap PRIVATE LRC_HAVE_CGAL=1 CGAL_EIGEN3_ENABLED=1)
else()
  message(STATUS "CGAL not found: lrc-bench-arap is built without the CGAL comparison")
  target_compile_definitions(lrc-bench-arap PRIVATE LRC_HAVE_CGAL=0)
endif()

# Crowds: N instances on 1..T threads (tools::PoseCrowd, as lrc-pose
# --instances/--threads), and the batched multi-instance substitution.
find_package(Threads REQUIRED)
add_executable(lrc-bench-crowd bench_crowd.cpp)
target_link_libraries(lrc-bench-crowd PRIVATE lrc::offline lrc_tool_support lrc_warnings Threads::Threads)
target_include_directories(lrc-bench-crowd PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
# Skinned characters: lrc (handles from joints, Blend::rotation) beside the runtime's
# linear blend skinning on the same frames: the procedural skinned arm, fox.glb, cesium-man.glb.
add_executable(lrc-bench-skin bench_skin.cpp)
target_link_libraries(lrc-bench-skin PRIVATE lrc::offline lrc_tool_support lrc_warnings)
# What a width-1 factor column costs the substitution: synthetic factors of constant,
# variable and chained column lengths (runtime/src: the kernel and its per-CPU build).
add_executable(lrc-bench-width1 bench_width1.cpp)
target_link_libraries(lrc-bench-width1 PRIVATE lrc::runtime lrc_tool_support lrc_warnings)
target_include_directories(lrc-bench-width1 PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
