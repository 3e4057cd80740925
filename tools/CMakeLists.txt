# Developer tools that are not part of the installed command line.

# Generates data/demo/walk.bvh, the synthetic clip scripts/demo runs on (real CMU takes cannot
# be redistributed with trajex).
add_executable(trajex_make_demo_clip make_demo_clip.cpp)
target_link_libraries(trajex_make_demo_clip PRIVATE trajex::core)
trajex_set_warnings(trajex_make_demo_clip)
