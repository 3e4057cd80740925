# trajex::scene — multi-character scenes read from JSON (nlohmann-json); kept out of
# trajex::core so that the core stays Eigen-only.
add_library(trajex_scene src/scene.cpp src/json_text.cpp)
add_library(trajex::scene ALIAS trajex_scene)
target_link_libraries(trajex_scene PUBLIC trajex::core nlohmann_json::nlohmann_json)
trajex_set_warnings(trajex_scene)
trajex_install_library(trajex_scene)
