# trajex::segmentation — cuts takes into clips where the way the body moves changes (methods in one
# table, segment_take.h), evaluation against labels, and the segment and label files (segments_io).
add_library(trajex_segmentation src/segmentation.cpp src/pose_features.cpp src/barbic.cpp
  src/segment_take.cpp src/transitions.cpp
  src/segments_io.cpp)
add_library(trajex::segmentation ALIAS trajex_segmentation)
# nlohmann-json is public: formatSegmentsJson takes extra keys as a JSON object.
target_link_libraries(trajex_segmentation PUBLIC trajex::core nlohmann_json::nlohmann_json)
trajex_set_warnings(trajex_segmentation)
trajex_install_library(trajex_segmentation)
