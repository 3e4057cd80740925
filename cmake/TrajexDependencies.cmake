# Finds every dependency as a Debian package and stops with the package name when one is missing.

macro(trajex_require found package_name what)
  if(NOT ${found})
    message(FATAL_ERROR "trajex: ${what} not found. Install the Debian package: "
                        "apt-get install -y ${package_name}  (or run scripts/setup-deps as root)")
  endif()
endmacro()

find_package(Eigen3 3.4 QUIET NO_MODULE)
trajex_require(Eigen3_FOUND libeigen3-dev "Eigen 3.4")

find_package(Threads REQUIRED)

# nlohmann-json: reports, scenes and segment files; the operations layer always needs it.
find_package(nlohmann_json 3 QUIET CONFIG)
trajex_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")

if(TRAJEX_BUILD_CLI OR TRAJEX_BUILD_VIS)
  find_package(CLI11 QUIET CONFIG)
  trajex_require(CLI11_FOUND libcli11-dev "CLI11")
  find_package(fmt QUIET CONFIG)
  trajex_require(fmt_FOUND libfmt-dev "fmt")
endif()

if(TRAJEX_BUILD_CLI)
  # Makes the man page from trajex --help at build time.
  find_program(HELP2MAN_EXECUTABLE help2man)
  trajex_require(HELP2MAN_EXECUTABLE help2man "help2man (makes the trajex man page)")
endif()

find_package(TBB QUIET CONFIG)
trajex_require(TBB_FOUND libtbb-dev "oneTBB")

# tinygltf: glTF 2.0 export (core/io/gltf.h); Debian ships it as a shared library.
find_package(TinyGLTF QUIET CONFIG)
trajex_require(TinyGLTF_FOUND libtinygltf-dev "tinygltf (glTF export)")

if(TRAJEX_BUILD_VIS)
  # Debian's VTK 9.1 is built for X11/GLX; its config needs MPI's C component (C is enabled above).
  find_package(VTK 9.1 QUIET COMPONENTS
    CommonCore CommonDataModel CommonColor CommonTransforms FiltersCore FiltersSources
    FiltersGeneral RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
    RenderingContext2D RenderingContextOpenGL2 InteractionStyle ChartsCore ViewsContext2D
    IOImage IOMovie IOOggTheora ImagingCore)
  trajex_require(VTK_FOUND libvtk9-dev "VTK 9.1 (with the components trajex renders with)")
  # MP4 (H.264) and WebM (VP9) video on FFmpeg's libraries (vis/CMakeLists.txt makes the
  # imported target).
  find_package(PkgConfig QUIET)
  trajex_require(PKG_CONFIG_FOUND pkg-config "pkg-config")
  pkg_check_modules(_TRAJEX_FFMPEG_PROBE QUIET libavcodec libavformat libswscale libavutil)
  trajex_require(_TRAJEX_FFMPEG_PROBE_FOUND
    "libavcodec-dev libavformat-dev libswscale-dev libavutil-dev"
    "FFmpeg's libavcodec, libavformat, libswscale and libavutil")
endif()

if(TRAJEX_BUILD_GUI)
  if(NOT TRAJEX_BUILD_VIS)
    message(FATAL_ERROR "trajex: TRAJEX_BUILD_GUI needs TRAJEX_BUILD_VIS=ON")
  endif()
  find_package(Qt6 6.4 QUIET COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Concurrent Test)
  trajex_require(Qt6_FOUND "qt6-base-dev libqt6opengl6-dev" "Qt 6 (Widgets, OpenGLWidgets)")
endif()

if(TRAJEX_BUILD_PYTHON)
  # Debian's interpreter unless told otherwise: a python3 earlier on PATH (pyenv, a virtualenv)
  # would be found first, without Debian's python3-numpy, and the module would not import in
  # the python3 the packages below belong to. -DPython3_EXECUTABLE=... builds for another one.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the trajex module is for")
  endif()
  find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module NumPy)
  trajex_require(Python3_Interpreter_FOUND python3 "Python 3")
  trajex_require(Python3_Development.Module_FOUND python3-dev "the Python 3 headers")
  trajex_require(Python3_NumPy_FOUND python3-numpy "NumPy")
  # After Python3: pybind11 then builds for the interpreter found above.
  find_package(pybind11 2.6 QUIET CONFIG)
  trajex_require(pybind11_FOUND pybind11-dev "pybind11")
  if(BUILD_TESTING)
    # The module's tests run with pytest; docs/example.py plots with matplotlib.
    foreach(module_package pytest:python3-pytest matplotlib:python3-matplotlib)
      string(REPLACE ":" ";" module_package ${module_package})
      list(GET module_package 0 python_module)
      list(GET module_package 1 debian_package)
      execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${python_module}"
                      RESULT_VARIABLE import_failed OUTPUT_QUIET ERROR_QUIET)
      if(import_failed)
        set(${python_module}_imported OFF)
      else()
        set(${python_module}_imported ON)
      endif()
      trajex_require(${python_module}_imported ${debian_package}
                     "${python_module} for ${Python3_EXECUTABLE}")
    endforeach()
  endif()
endif()

if(BUILD_TESTING)
  find_package(GTest QUIET CONFIG)
  trajex_require(GTest_FOUND "libgtest-dev libgmock-dev" "GoogleTest")
  include(GoogleTest)
  if(TRAJEX_BUILD_VIS)
    # The video tests check trajex's MP4 and WebM files with FFmpeg's own programs.
    find_program(TRAJEX_FFPROBE ffprobe)
    find_program(TRAJEX_FFMPEG ffmpeg)
    trajex_require(TRAJEX_FFPROBE ffmpeg "ffprobe (the video tests)")
    trajex_require(TRAJEX_FFMPEG ffmpeg "ffmpeg (the video tests)")
  endif()
endif()

if(TRAJEX_BUILD_BENCH)
  find_package(benchmark QUIET CONFIG)
  trajex_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")
endif()

# MPI's C bindings for batches across machines (OpenMPI comes with Debian's VTK). Optional:
# without them batches run on one machine.
if(TRAJEX_MPI)
  find_package(MPI COMPONENTS C)
endif()
