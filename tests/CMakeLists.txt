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

# The glTF tests' own reader of glTF files: tinygltf's parser, then code of its own
# (support/gltf_reader.h), independent of the writer in core. Tests that link it also find the
# node tools (support/js_tools.h): the Khronos glTF-Validator and three.js's GLTFLoader, run by
# tests/js from the npm packages scripts/setup-js-tools installs into a folder of the build.
# Without node or that folder those checks are skipped, except under CI, where they fail.
set(TRAJEX_JS_TOOLS_DIR ${CMAKE_BINARY_DIR}/js-tools CACHE PATH
    "Folder with the glTF tests' npm tools (scripts/setup-js-tools BUILD_DIR installs them)")
find_program(TRAJEX_NODE_EXECUTABLE node)
if(NOT TRAJEX_NODE_EXECUTABLE)
  set(TRAJEX_NODE_EXECUTABLE "")
endif()
add_library(trajex_gltf_reader STATIC support/gltf_reader.cpp)
target_link_libraries(trajex_gltf_reader PUBLIC TinyGLTF::TinyGLTF Eigen3::Eigen)
target_include_directories(trajex_gltf_reader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(trajex_gltf_reader PUBLIC TRAJEX_NODE="${TRAJEX_NODE_EXECUTABLE}"
  TRAJEX_JS_TOOLS_DIR="${TRAJEX_JS_TOOLS_DIR}" TRAJEX_JS_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/js")
trajex_set_warnings(trajex_gltf_reader)

trajex_add_test(core_unit_tests LABEL unit
  SOURCES core/choices_test.cpp core/rotation_test.cpp core/skeleton_test.cpp core/kinematics_test.cpp core/filter_test.cpp core/ik_test.cpp
  LIBS trajex::core)
# ik_test.cpp checks the solver's tree Cholesky (core/src/tree_block_cholesky.h) on its own too.
target_include_directories(core_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
# The convolution as a build without FFTW has it (TRAJEX_FFTW=OFF), checked in every build: its
# source compiled again here without TRAJEX_USE_FFTW, ahead of the library's own.
trajex_add_test(convolution_without_fftw_tests LABEL unit
  SOURCES core/convolution_fallback_test.cpp ${PROJECT_SOURCE_DIR}/core/src/convolution.cpp
  LIBS trajex::core)
trajex_add_test(core_io_tests LABEL io
  SOURCES core/atomic_file_test.cpp core/bvh_io_test.cpp core/asf_amc_io_test.cpp core/malformed_test.cpp core/number_parse_test.cpp
    core/gltf_io_test.cpp
    core/npy_test.cpp
  LIBS trajex::core trajex_gltf_reader)
# The number parser is internal to the readers; its test reads the private header.
target_include_directories(core_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
trajex_add_test(core_realdata_tests LABEL realdata
  SOURCES core/realdata_test.cpp core/filter_realdata_test.cpp core/ik_realdata_test.cpp core/retarget_test.cpp
  LIBS trajex::core)

trajex_add_test(segmentation_tests LABEL realdata SOURCES segmentation/segmentation_test.cpp
  segmentation/baseline_test.cpp segmentation/transitions_test.cpp
  LIBS trajex::segmentation)

trajex_add_test(scene_tests LABEL unit SOURCES core/scene_test.cpp LIBS trajex::ops)
trajex_add_test(ops_realdata_tests LABEL realdata SOURCES ops/exaggerate_realdata_test.cpp
  ops/segment_benchmark_test.cpp ops/gltf_realdata_test.cpp ops/compose_cache_realdata_test.cpp
  LIBS trajex::ops trajex_gltf_reader)

if(TRAJEX_BUILD_VIS)
  trajex_add_test(vis_render_tests LABEL render SOURCES vis/render_test.cpp LIBS trajex::vis)
  pkg_check_modules(THEORADEC REQUIRED IMPORTED_TARGET theoradec ogg)
  trajex_add_test(vis_theora_tests LABEL unit SOURCES vis/theora_test.cpp
    LIBS trajex::vis PkgConfig::THEORADEC VTK::CommonCore VTK::CommonDataModel)
endif()

if(TARGET trajex_gui)
  add_executable(gui_tests gui/gui_test.cpp)
  # Its own main (a QApplication first), so not GTest::gtest_main.
  target_link_libraries(gui_tests PRIVATE trajex_gui Qt6::Test GTest::gtest trajex_gltf_reader)
  target_include_directories(gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(gui_tests PRIVATE
    TRAJEX_DEFAULT_DATA_DIR="${TRAJEX_DEFAULT_DATA_DIR}"
    TRAJEX_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    TRAJEX_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TRAJEX_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/gui_output"
    TRAJEX_FFMPEG="${TRAJEX_FFMPEG}")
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
  # Hostile inputs and outputs (tests/data/hostile and generated cases), each run bounded in time
  # and memory.
  trajex_add_test(hostile_tests LABEL cli SOURCES cli/hostile_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(hostile_tests PRIVATE TRAJEX_CLI="$<TARGET_FILE:trajex>")
  if(TARGET trajex_vis)
    target_compile_definitions(hostile_tests PRIVATE TRAJEX_HAS_VIS=1)
  endif()
  add_dependencies(hostile_tests trajex)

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

  # glTF from the command line, checked as its users would (the validator, three.js).
  trajex_add_test(gltf_cli_tests LABEL cli SOURCES cli/gltf_cli_test.cpp
    LIBS trajex_gltf_reader nlohmann_json::nlohmann_json)
  target_compile_definitions(gltf_cli_tests PRIVATE TRAJEX_CLI="$<TARGET_FILE:trajex>"
    TRAJEX_CLI_BUILDS_BODIES=$<BOOL:${TRAJEX_BUILD_VIS}>)
  add_dependencies(gltf_cli_tests trajex)
endif()

if(TRAJEX_BUILD_CLI AND TRAJEX_BUILD_VIS)
  # trajex_render_test(NAME [BASELINE OTHER] [MISMATCH] ARGS...) adds the CTest test render.NAME:
  #   trajex ARGS... --compare data/baselines/NAME.png -o <build>/tests/render_output/NAME.png
  # which passes when the image is within the render tolerance of the baseline and otherwise
  # leaves render_output/NAME.png and NAME.diff.png to look at. ctest hands its environment on,
  # so `TRAJEX_UPDATE_BASELINES=1 ctest -L render` rewrites the baselines that are missing or
  # differ. BASELINE compares with another test's baseline; MISMATCH expects the image to differ
  # from it (the comparison line, with both images written) and never updates it.
  set(TRAJEX_RENDER_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/render_output)
  file(MAKE_DIRECTORY ${TRAJEX_RENDER_OUTPUT_DIR})
  function(trajex_render_test name)
    cmake_parse_arguments(T "MISMATCH" "BASELINE" "" ${ARGN})
    if(NOT T_BASELINE)
      set(T_BASELINE ${name})
    endif()
    add_test(NAME render.${name}
      COMMAND trajex ${T_UNPARSED_ARGUMENTS}
              --compare ${PROJECT_SOURCE_DIR}/data/baselines/${T_BASELINE}.png
              -o ${TRAJEX_RENDER_OUTPUT_DIR}/${name}.png)
    set_tests_properties(render.${name} PROPERTIES LABELS render)
    # Offscreen rendering needs an X server (scripts/test runs ctest under xvfb-run). Without one
    # the test is skipped, as the C++ render tests are, except under CI, where it fails.
    if(NOT DEFINED ENV{CI})
      set_tests_properties(render.${name} PROPERTIES
        SKIP_REGULAR_EXPRESSION "no X display|cannot open the X display")
    endif()
    if(T_MISMATCH)
      set_tests_properties(render.${name} PROPERTIES
        PASS_REGULAR_EXPRESSION "differs from baseline .* above tolerance .*\\.diff\\.png"
        ENVIRONMENT_MODIFICATION "TRAJEX_UPDATE_BASELINES=unset:")
    endif()
  endfunction()

  set(DEMO ${PROJECT_SOURCE_DIR}/data/demo/walk.bvh)
  set(SCENES ${PROJECT_SOURCE_DIR}/data/scenes)
  trajex_render_test(one_skeleton render ${DEMO} --frame 120 --size 640x360)
  trajex_render_test(two_characters render ${SCENES}/walk_with_child.json --frame 60 --size 640x360)
  # An adult and a 6-year-old with bodies (CDC 2000 build for each age, dual-quaternion skinning).
  trajex_render_test(bodies_adult_child render ${SCENES}/walk_with_child.json --frame 60
    --size 640x360 --show body)
  # The punch of CMU 02_05 with its body's surface exaggerated (cartoon filter, A = 3 σ²): the
  # fist swells and smears along the punch. Real data: disabled where it is absent, except in CI.
  set(PUNCH ${TRAJEX_DEFAULT_DATA_DIR}/asf-amc/02/02_05.amc)
  trajex_render_test(surface_punch render ${PUNCH} --show body --surface --mode cartoon
    --amount 0.03 --frame 310 --size 640x360)
  if(NOT EXISTS ${PUNCH} AND NOT DEFINED ENV{CI})
    set_tests_properties(render.surface_punch PROPERTIES DISABLED TRUE)
  endif()
  trajex_render_test(trajectories_ghosts render ${DEMO} --stretch 2 --stretch-frames 60:150
    --joints LeftWrist,RightAnkle --ik --show trajectories,ghosts --frame 120 --size 640x360)
  trajex_render_test(plot_trajectory plot ${DEMO} --kind trajectory --joints LeftWrist
    --mode cartoon --amount 0.03 --size 640x360)
  trajex_render_test(plot_response plot ${DEMO} --kind response --joints LeftWrist,RightAnkle
    --size 640x360)
  # Wider: the title names the filter and the IK.
  trajex_render_test(plot_bone_length plot ${DEMO} --kind bone-length --amount 0.03 --size 800x450)
  trajex_render_test(plot_segments_2x plot ${DEMO} --kind segments --scale 2 --size 640x360
    --segments ${CMAKE_CURRENT_SOURCE_DIR}/data/walk_three_segments.csv)
  # The walk 30 frames later is far from the baseline: the comparison can fail.
  trajex_render_test(one_skeleton_other_frame BASELINE one_skeleton MISMATCH
    render ${DEMO} --frame 150 --size 640x360)
endif()

if(TRAJEX_BUILD_VIS)
  # Bodies: the mesh (trajex::body, VTK) and its skinning (core), on the bundled walk and CMU 02_05.
  trajex_add_test(body_tests LABEL unit SOURCES body/body_test.cpp LIBS trajex::body trajex::ops)
  # Surface exaggeration: filtered vertex trajectories, volumes, flipped triangles.
  trajex_add_test(surface_tests LABEL unit SOURCES body/surface_test.cpp
    LIBS trajex::body trajex::ops)
endif()

if(TRAJEX_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TRAJEX_BUILD_CLI)
  # --units on every command that writes BVH, and positions as NumPy arrays; then the arrays read
  # by numpy.load itself (Debian's python3-numpy and python3-pytest, under TRAJEX_PYTHON3).
  trajex_add_test(cli_units_tests LABEL cli SOURCES cli/units_npy_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_units_tests PRIVATE TRAJEX_CLI="$<TARGET_FILE:trajex>")
  add_dependencies(cli_units_tests trajex)
  set(TRAJEX_PYTHON3 /usr/bin/python3 CACHE FILEPATH
      "Python 3 with NumPy and pytest, for the tests that read trajex's outputs with NumPy")
  add_test(NAME cli.npy_read_by_numpy
    COMMAND ${TRAJEX_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli/npy_test.py)
  set_tests_properties(cli.npy_read_by_numpy PROPERTIES LABELS cli
    ENVIRONMENT "TRAJEX_CLI=$<TARGET_FILE:trajex>;TRAJEX_DEFAULT_DATA_DIR=${TRAJEX_DEFAULT_DATA_DIR};TRAJEX_PROJECT_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()

if(TRAJEX_BUILD_CLI AND TRAJEX_BUILD_VIS)
  # exaggerate --surface (bodies need trajex-full): its .npy, .pc2 and .obj read with NumPy.
  add_test(NAME cli.surface_read_by_numpy
    COMMAND ${TRAJEX_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli/surface_test.py)
  set_tests_properties(cli.surface_read_by_numpy PROPERTIES LABELS cli
    ENVIRONMENT "TRAJEX_CLI=$<TARGET_FILE:trajex>;TRAJEX_PROJECT_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  # Bodies in Blender (Debian's blender, scripts/setup-deps --test): glTF imported and played, a
  # surface cache on the Mesh Cache modifier.
  add_test(NAME cli.bodies_in_blender
    COMMAND ${TRAJEX_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli/blender_test.py)
  set_tests_properties(cli.bodies_in_blender PROPERTIES LABELS cli
    ENVIRONMENT "TRAJEX_CLI=$<TARGET_FILE:trajex>;TRAJEX_DEFAULT_DATA_DIR=${TRAJEX_DEFAULT_DATA_DIR};TRAJEX_PROJECT_DATA_DIR=${PROJECT_SOURCE_DIR}/data")

  # MP4 and WebM through FFmpeg, checked with ffprobe and decoded with ffmpeg (Debian's ffmpeg).
  trajex_add_test(vis_video_tests LABEL render SOURCES vis/video_test.cpp
    LIBS trajex::vis VTK::CommonCore VTK::CommonDataModel)
  target_compile_definitions(vis_video_tests PRIVATE TRAJEX_CLI="$<TARGET_FILE:trajex>"
    TRAJEX_FFPROBE="${TRAJEX_FFPROBE}" TRAJEX_FFMPEG="${TRAJEX_FFMPEG}")
  add_dependencies(vis_video_tests trajex)
endif()

add_subdirectory(fuzz)
add_subdirectory(install)

# The shell scripts users run (scripts/bench is run by hand, not by any other test): they parse.
file(GLOB trajex_scripts ${PROJECT_SOURCE_DIR}/scripts/*)
add_test(NAME scripts.parse
  COMMAND bash -c "for script; do bash -n \"$script\" || exit 1; done" scripts ${trajex_scripts})
set_tests_properties(scripts.parse PROPERTIES LABELS unit)
