# trajex::segmentation — cuts takes into clips where the filter response changes; evaluation
# against labels.
add_library(trajex_segmentation src/segmentation.cpp src/barbic.cpp src/segment_take.cpp)
add_library(trajex::segmentation ALIAS trajex_segmentation)
target_link_libraries(trajex_segmentation PUBLIC trajex::core)
trajex_set_warnings(trajex_segmentation)
trajex_install_library(trajex_segmentation)
