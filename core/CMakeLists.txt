# trajex::core — the motion model, readers/writers, kinematics. Depends on Eigen only.
add_library(trajex_core
  src/error.cpp
  src/rotation.cpp
  src/skeleton.cpp
  src/motion.cpp
  src/kinematics.cpp
  src/io/text.cpp
  src/io/atomic_file.cpp
  src/io/bvh_reader.cpp
  src/io/bvh_writer.cpp
  src/io/asf_reader.cpp
  src/io/amc_reader.cpp
  src/io/reader.cpp
  src/io/positions_csv.cpp
)
add_library(trajex::core ALIAS trajex_core)
target_include_directories(trajex_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trajex_core PUBLIC Eigen3::Eigen)
target_compile_features(trajex_core PUBLIC cxx_std_20)
trajex_set_warnings(trajex_core)
