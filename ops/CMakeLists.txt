# trajex::ops — one function per job a user asks for (load, filter, fit end points, exaggerate,
# retarget, compose, segment, evaluate, what to show in a render or plot): a request struct in, a
# result with its report out, reports as JSON in one place. The command line, batch, the
# desktop application and the Python module call these and only parse options and format output.
add_library(trajex_ops
  src/load.cpp
  src/options.cpp
  src/request_args.cpp
  src/filter.cpp
  src/fit.cpp
  src/exaggerate.cpp
  src/surface.cpp
  src/retarget.cpp
  src/compose.cpp
  src/segment.cpp
  src/segment_benchmark.cpp
  src/show.cpp
  src/report_json.cpp
)
add_library(trajex::ops ALIAS trajex_ops)
target_include_directories(trajex_ops PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trajex_ops
  PUBLIC trajex::core trajex::scene trajex::segmentation nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt TBB::tbb)
trajex_set_warnings(trajex_ops)
trajex_install_library(trajex_ops)
