# Google Benchmark programs; scripts/bench builds and runs them all.
add_executable(trajex_core_bench core_bench.cpp)
target_link_libraries(trajex_core_bench PRIVATE trajex::core benchmark::benchmark)
target_compile_definitions(trajex_core_bench PRIVATE
  TRAJEX_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/mocap"
  TRAJEX_DEMO_CLIP="${PROJECT_SOURCE_DIR}/data/demo/walk.bvh")
trajex_set_warnings(trajex_core_bench)

add_executable(trajex_filter_bench filter_bench.cpp)
target_link_libraries(trajex_filter_bench PRIVATE trajex::core benchmark::benchmark)
trajex_set_warnings(trajex_filter_bench)

add_executable(trajex_ik_bench ik_bench.cpp)
target_link_libraries(trajex_ik_bench PRIVATE trajex::core benchmark::benchmark)
target_compile_definitions(trajex_ik_bench PRIVATE TRAJEX_DEMO_CLIP="${PROJECT_SOURCE_DIR}/data/demo/walk.bvh")
trajex_set_warnings(trajex_ik_bench)

add_executable(trajex_segmentation_bench segmentation_bench.cpp)
target_link_libraries(trajex_segmentation_bench PRIVATE trajex::segmentation benchmark::benchmark)
target_compile_definitions(trajex_segmentation_bench PRIVATE
  TRAJEX_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/mocap")
trajex_set_warnings(trajex_segmentation_bench)

if(TARGET trajex_vis)
  add_executable(trajex_render_bench render_bench.cpp)
  target_link_libraries(trajex_render_bench PRIVATE trajex::vis benchmark::benchmark)
  target_compile_definitions(trajex_render_bench PRIVATE
    TRAJEX_DEMO_CLIP="${PROJECT_SOURCE_DIR}/data/demo/walk.bvh")
  trajex_set_warnings(trajex_render_bench)

  add_executable(trajex_body_bench body_bench.cpp)
  target_link_libraries(trajex_body_bench PRIVATE trajex::body benchmark::benchmark TBB::tbb)
  target_compile_definitions(trajex_body_bench PRIVATE
    TRAJEX_DEMO_CLIP="${PROJECT_SOURCE_DIR}/data/demo/walk.bvh"
    TRAJEX_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/mocap")
  trajex_set_warnings(trajex_body_bench)
endif()

if(TRAJEX_BUILD_CLI AND BUILD_TESTING)
  # Runs the trajex command line over a library the test support code generates.
  add_executable(trajex_batch_bench batch_bench.cpp)
  target_link_libraries(trajex_batch_bench PRIVATE trajex_motion_library benchmark::benchmark)
  target_compile_definitions(trajex_batch_bench PRIVATE
    TRAJEX_CLI="$<TARGET_FILE:trajex>"
    TRAJEX_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/mocap")
  if(TRAJEX_MPI AND MPI_C_FOUND)
    target_compile_definitions(trajex_batch_bench PRIVATE TRAJEX_MPIRUN="${MPIEXEC_EXECUTABLE}")
  endif()
  add_dependencies(trajex_batch_bench trajex)
  trajex_set_warnings(trajex_batch_bench)
endif()

if(TARGET trajex_gui)
  add_executable(trajex_gui_bench gui_bench.cpp)
  target_link_libraries(trajex_gui_bench PRIVATE trajex_gui Qt6::Test benchmark::benchmark)
  add_dependencies(trajex_gui_bench trajex-gui)
  target_compile_definitions(trajex_gui_bench PRIVATE
    TRAJEX_DEMO_CLIP="${PROJECT_SOURCE_DIR}/data/demo/walk.bvh"
    TRAJEX_GUI_EXE="$<TARGET_FILE:trajex-gui>"
    TRAJEX_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data/mocap")
  trajex_set_warnings(trajex_gui_bench)
endif()
