# The `trajex` Python module (pybind11): the operations layer for Python and notebooks. It links
# the static libraries (built position-independent for it, see the top-level CMakeLists) and
# needs only the interpreter, NumPy and the shared libraries they link (TBB, fmt) at run time.
pybind11_add_module(trajex_python MODULE NO_EXTRAS
  src/module.cpp
  src/errors.cpp
  src/json_to_python.cpp
  src/arrays.cpp
  src/keywords.cpp
  src/take.cpp
  src/operations.cpp
)
# trajex.cpython-311-x86_64-linux-gnu.so beside nothing else, so PYTHONPATH can name the folder.
set_target_properties(trajex_python PROPERTIES
  OUTPUT_NAME trajex
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/module)
target_link_libraries(trajex_python PRIVATE trajex::ops nlohmann_json::nlohmann_json)
trajex_set_warnings(trajex_python)

# Where `cmake --install` puts it, relative to the prefix: the first site folder of the
# interpreter that lies under the prefix — Python3_SITEARCH (Debian's /usr/lib/python3/
# dist-packages, for the prefix /usr) or sysconfig's platlib, where pip installs (Debian's
# /usr/local/lib/python3.11/dist-packages, for the default prefix /usr/local) — so that python3
# imports it without PYTHONPATH; under another prefix lib/pythonX.Y/site-packages, for
# PYTHONPATH. -DTRAJEX_PYTHON_INSTALL_DIR=... chooses another folder.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE python_platlib OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set(default_python_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
foreach(site IN ITEMS "${Python3_SITEARCH}" "${python_platlib}")
  if(site)
    cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${site}" NORMALIZE site_under_prefix)
    if(site_under_prefix)
      cmake_path(RELATIVE_PATH site BASE_DIRECTORY ${CMAKE_INSTALL_PREFIX}
                 OUTPUT_VARIABLE default_python_dir)
      break()
    endif()
  endif()
endforeach()
set(TRAJEX_PYTHON_INSTALL_DIR ${default_python_dir} CACHE STRING
    "Where the trajex Python module is installed, relative to the prefix")
install(TARGETS trajex_python LIBRARY DESTINATION ${TRAJEX_PYTHON_INSTALL_DIR})
