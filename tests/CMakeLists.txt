# GoogleTest suites, one executable per module and kind, labelled for ctest -L.

set(TRAJEX_DEFAULT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/mocap" CACHE PATH
    "Real mocap takes used by the realdata tests (overridden by $TRAJEX_DATA_DIR)")

add_library(trajex_test_support INTERFACE)
target_include_directories(trajex_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(trajex_test_support INTERFACE
  TRAJEX_DEFAULT_DATA_DIR="${TRAJEX_DEFAULT_DATA_DIR}"
  TRAJEX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TRAJEX_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(trajex_test_support INTERFACE GTest::gtest GTest::gtest_main GTest::gmock)

# trajex_add_test(<name> LABEL <label> SOURCES ... LIBS ...)
function(trajex_add_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE trajex_test_support ${T_LIBS})
  trajex_set_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

trajex_add_test(core_unit_tests LABEL unit
  SOURCES core/rotation_test.cpp core/skeleton_test.cpp core/kinematics_test.cpp core/filter_test.cpp core/ik_test.cpp
  LIBS trajex::core)
trajex_add_test(core_io_tests LABEL io
  SOURCES core/bvh_io_test.cpp core/asf_amc_io_test.cpp core/malformed_test.cpp core/number_parse_test.cpp
  LIBS trajex::core)
# The number parser is internal to the readers; its test reads the private header.
target_include_directories(core_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
trajex_add_test(core_realdata_tests LABEL realdata
  SOURCES core/realdata_test.cpp core/filter_realdata_test.cpp core/ik_realdata_test.cpp core/retarget_test.cpp
  LIBS trajex::core)

trajex_add_test(segmentation_tests LABEL realdata SOURCES segmentation/segmentation_test.cpp
  segmentation/baseline_test.cpp
  LIBS trajex::segmentation)

if(TARGET trajex_scene)
  trajex_add_test(scene_tests LABEL unit SOURCES core/scene_test.cpp LIBS trajex::scene)
endif()

if(TRAJEX_BUILD_VIS)
  trajex_add_test(vis_render_tests LABEL render SOURCES vis/render_test.cpp LIBS trajex::vis)
  target_compile_definitions(vis_render_tests PRIVATE
    TRAJEX_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/render_output")
  pkg_check_modules(THEORADEC REQUIRED IMPORTED_TARGET theoradec ogg)
  trajex_add_test(vis_theora_tests LABEL unit SOURCES vis/theora_test.cpp
    LIBS trajex::vis PkgConfig::THEORADEC VTK::CommonCore VTK::CommonDataModel)
endif()

if(TARGET trajex_gui)
  add_executable(gui_tests gui/gui_test.cpp)
  # Its own main (a QApplication first), so not GTest::gtest_main.
  target_link_libraries(gui_tests PRIVATE trajex_gui Qt6::Test GTest::gtest)
  target_include_directories(gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(gui_tests PRIVATE
    TRAJEX_DEFAULT_DATA_DIR="${TRAJEX_DEFAULT_DATA_DIR}"
    TRAJEX_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    TRAJEX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TRAJEX_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/gui_output")
  trajex_set_warnings(gui_tests)
  # One main window at a time on the test display: two would take the keyboard focus from each
  # other, and the tests check shortcuts and activation.
  gtest_discover_tests(gui_tests PROPERTIES LABELS gui RESOURCE_LOCK test_display_focus
                       DISCOVERY_TIMEOUT 60)
endif()

if(TRAJEX_BUILD_CLI)
  trajex_add_test(cli_tests LABEL cli SOURCES cli/cli_test.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_tests PRIVATE TRAJEX_CLI="$<TARGET_FILE:trajex>")
  if(TARGET trajex_vis)
    target_compile_definitions(cli_tests PRIVATE TRAJEX_HAS_VIS=1)
  endif()
  add_dependencies(cli_tests trajex)

  add_library(trajex_motion_library STATIC support/motion_library.cpp)
  target_link_libraries(trajex_motion_library PUBLIC trajex::core)
  target_include_directories(trajex_motion_library PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  trajex_set_warnings(trajex_motion_library)
  trajex_add_test(batch_tests LABEL cli SOURCES cli/batch_test.cpp
    LIBS trajex_motion_library nlohmann_json::nlohmann_json)
  target_compile_definitions(batch_tests PRIVATE TRAJEX_CLI="$<TARGET_FILE:trajex>")
  if(TRAJEX_MPI AND MPI_C_FOUND)
    target_compile_definitions(batch_tests PRIVATE TRAJEX_MPIRUN="${MPIEXEC_EXECUTABLE}")
  endif()
  add_dependencies(batch_tests trajex)
endif()

add_subdirectory(fuzz)
add_subdirectory(install)
