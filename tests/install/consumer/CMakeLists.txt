# A program outside trajex's tree that uses the installed package the way a user's project would:
# find_package(trajex) and the imported targets. tests/install/install_test.cmake builds it
# against a temporary prefix.
cmake_minimum_required(VERSION 3.25)
project(trajex_consumer LANGUAGES CXX)

find_package(trajex REQUIRED)
message(STATUS "trajex ${trajex_VERSION} from ${trajex_DIR}")

add_executable(trajex_consumer main.cpp)
target_link_libraries(trajex_consumer PRIVATE trajex::core)
# The other installed libraries, each used once so that its dependencies are really linked.
foreach(component segmentation scene ops batch vis)
  if(TARGET trajex::${component})
    string(TOUPPER ${component} upper)
    target_link_libraries(trajex_consumer PRIVATE trajex::${component})
    target_compile_definitions(trajex_consumer PRIVATE TRAJEX_CONSUMER_${upper}=1)
  endif()
endforeach()
