# The installed package (label install): `cmake --install` into a temporary prefix, then a
# consumer project built against it with find_package(trajex) and with pkg-config; and the bash
# completion, run against the built program.

if(NOT TRAJEX_BUILD_CLI)
  return()  # the man page, the completion and the checks against `trajex info` need the CLI
endif()

get_property(installed_libraries GLOBAL PROPERTY TRAJEX_INSTALLED_LIBRARIES)
list(JOIN installed_libraries "," installed_libraries)
set(programs trajex)
if(TARGET trajex-gui)
  list(APPEND programs trajex-gui)
endif()
list(JOIN programs "," programs)
# What `trajex` hands render, plot and MPI batches to, when it is built.
set(full_program "")
if(TARGET trajex-full)
  set(full_program ${CMAKE_INSTALL_LIBEXECDIR}/trajex/trajex-full)
endif()
# The Python module, when built: imported from the prefix with PYTHONPATH.
set(python_args "")
if(TARGET trajex_python)
  set(python_args -DPYTHON=${Python3_EXECUTABLE} -DPYTHONDIR=${TRAJEX_PYTHON_INSTALL_DIR})
endif()
get_target_property(launcher trajex CXX_COMPILER_LAUNCHER)
if(NOT launcher)
  set(launcher "")
endif()

# In the sanitizer build the consumer is built with the same clang and links the sanitizer
# runtimes through the exported targets (trajex_install_library adds -fsanitize there), so the
# consumer runs under ASan/UBSan like every other test.
add_test(NAME install.package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DTAKE=${PROJECT_SOURCE_DIR}/data/demo/walk.bvh
    -DVERSION=${PROJECT_VERSION}
    -DBINDIR=${CMAKE_INSTALL_BINDIR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR} -DMANDIR=${CMAKE_INSTALL_MANDIR}
    -DCOMPLETIONDIR=${TRAJEX_BASH_COMPLETION_DIR} -DCMAKEDIR=${TRAJEX_INSTALL_CMAKEDIR}
    -DLIBRARIES=${installed_libraries} -DPROGRAMS=${programs} -DFULL_PROGRAM=${full_program}
    -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DC_COMPILER=${CMAKE_C_COMPILER} -DCOMPILER_LAUNCHER=${launcher} ${python_args}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install.package PROPERTIES LABELS install TIMEOUT 300)

add_test(NAME install.bash_completion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh
          ${PROJECT_SOURCE_DIR}/cli/completion/trajex.bash $<TARGET_FILE:trajex>)
set_tests_properties(install.bash_completion PROPERTIES LABELS install TIMEOUT 60)
