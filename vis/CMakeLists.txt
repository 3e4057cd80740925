# trajex::vis — VTK scenes, charts and offscreen rendering (filled by the visualisation work).
add_library(trajex_vis INTERFACE)
add_library(trajex::vis ALIAS trajex_vis)
target_link_libraries(trajex_vis INTERFACE trajex::segmentation)
