# trajex::segmentation — cuts takes into clips (filled by the segmentation work).
add_library(trajex_segmentation INTERFACE)
add_library(trajex::segmentation ALIAS trajex_segmentation)
target_link_libraries(trajex_segmentation INTERFACE trajex::core)
