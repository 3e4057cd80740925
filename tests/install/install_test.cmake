# Installs a built trajex into a fresh prefix, checks what is there, and builds and runs a
# consumer with find_package(trajex) and one with pkg-config. Run by ctest (label install):
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DSOURCE_DIR=... -DTAKE=... -DVERSION=...
#         -DLIBDIR=... -DINCLUDEDIR=... -DBINDIR=... -DMANDIR=... -DCOMPLETIONDIR=... -DCMAKEDIR=...
#         -DLIBRARIES=a,b -DPROGRAMS=a,b -DGENERATOR=... -DCXX_COMPILER=... -DC_COMPILER=...
#         [-DCOMPILER_LAUNCHER=...] [-DPYTHON=... -DPYTHONDIR=...] -P install_test.cmake

cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "failed (${rc}): ${command}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

function(expect_file path)
  if(NOT EXISTS ${PREFIX}/${path})
    message(FATAL_ERROR "not installed: ${path}")
  endif()
endfunction()

function(expect_match text regex what)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "${what}: expected to match '${regex}', got:\n${text}")
  endif()
endfunction()

set(PREFIX ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
string(REPLACE "," ";" LIBRARIES "${LIBRARIES}")
string(REPLACE "," ";" PROGRAMS "${PROGRAMS}")

# 1. Install.
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})

# 2. What a user gets.
foreach(program IN LISTS PROGRAMS)
  expect_file(${BINDIR}/${program})
endforeach()
foreach(library IN LISTS LIBRARIES)
  string(REGEX REPLACE "^trajex_" "" component ${library})
  expect_file(${LIBDIR}/lib${library}.a)
  expect_file(${CMAKEDIR}/trajex-${component}-targets.cmake)
endforeach()
foreach(file ${INCLUDEDIR}/trajex/core/version.h ${INCLUDEDIR}/trajex/core/io/reader.h
             ${INCLUDEDIR}/trajex/segmentation/segment_take.h ${INCLUDEDIR}/trajex/batch/batch.h
             ${MANDIR}/man1/trajex.1 ${COMPLETIONDIR}/trajex ${LIBDIR}/pkgconfig/trajex.pc
             ${CMAKEDIR}/trajexConfig.cmake ${CMAKEDIR}/trajexConfigVersion.cmake)
  expect_file(${file})
endforeach()
file(GLOB_RECURSE stray RELATIVE ${PREFIX} ${PREFIX}/*.in ${PREFIX}/*.cpp)
if(stray)
  message(FATAL_ERROR "installed files that are not for users: ${stray}")
endif()

# The installed package must not point back into the checkout or the build folder.
file(GLOB package_files ${PREFIX}/${CMAKEDIR}/*.cmake ${PREFIX}/${LIBDIR}/pkgconfig/trajex.pc)
foreach(file IN LISTS package_files)
  file(READ ${file} text)
  foreach(dir ${SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${text}" "${dir}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} names ${dir}, which is not part of the installation")
    endif()
  endforeach()
endforeach()

set(trajex ${PREFIX}/${BINDIR}/trajex)
run(${trajex} --version)
expect_match("${run_output}" "^trajex ${VERSION}\n$" "trajex --version")
file(READ ${PREFIX}/${MANDIR}/man1/trajex.1 man)
expect_match("${man}" "\\.TH TRAJEX \"1\"" "trajex.1")
expect_match("${man}" "trajex \\\\- load, analyse and stylise" "trajex.1 name line")
expect_match("${man}" "trajex exaggerate" "trajex.1 subcommands")
expect_match("${man}" "keep(\\\\)?-feet" "trajex.1 subcommand options")
# Render and plot are handed to trajex-full in LIBEXECDIR (cli/src/full_program.h): the
# installed trajex finds it there, and their options are its.
if(FULL_PROGRAM)
  expect_file(${FULL_PROGRAM})
  run(${trajex} plot --help)
  expect_match("${run_output}" "--kind" "trajex plot --help, from the installed trajex-full")
endif()
run(${trajex} info ${TAKE})
string(REGEX MATCH "joints: +([0-9]+)" _ "${run_output}")
set(joints ${CMAKE_MATCH_1})
string(REGEX MATCH "frames: +([0-9]+)" _ "${run_output}")
set(frames ${CMAKE_MATCH_1})

# The Python module: in PYTHONDIR under the prefix, importable from there alone.
if(PYTHON)
  file(GLOB python_module ${PREFIX}/${PYTHONDIR}/trajex*.so)
  if(NOT python_module)
    message(FATAL_ERROR "not installed: ${PYTHONDIR}/trajex*.so")
  endif()
  set(ENV{PYTHONPATH} ${PREFIX}/${PYTHONDIR})
  # (Lines, not ';': that would split the argument into a CMake list.)
  run(${PYTHON} -c "import sys, trajex
t = trajex.load(sys.argv[1])
print(trajex.__file__)
print('joints', t.joint_count)
print('frames', t.frame_count)
print('positions', t.positions().shape)" ${TAKE})
  message(STATUS "python module:\n${run_output}")
  expect_match("${run_output}" "^${PREFIX}/${PYTHONDIR}/trajex[^\n]*\\.so\njoints ${joints}\nframes ${frames}\npositions \\(${frames}, ${joints}, 3\\)\n$"
               "import trajex from the prefix")
  unset(ENV{PYTHONPATH})
endif()

# 3. A CMake project with find_package(trajex).
set(consumer_build ${WORK_DIR}/consumer-cmake)
set(configure_args -G ${GENERATOR} -S ${SOURCE_DIR}/tests/install/consumer -B ${consumer_build}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${PREFIX}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_C_COMPILER=${C_COMPILER})
if(COMPILER_LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${COMPILER_LAUNCHER})
endif()
run(${CMAKE_COMMAND} ${configure_args})
run(${CMAKE_COMMAND} --build ${consumer_build})
run(${consumer_build}/trajex_consumer ${TAKE})
set(consumer "${run_output}")
message(STATUS "find_package consumer:\n${consumer}")
expect_match("${consumer}" "trajex ${VERSION}\njoints ${joints}\nframes ${frames}\n" "consumer")
if("trajex_segmentation" IN_LIST LIBRARIES)
  run(${trajex} segment ${TAKE} -o ${WORK_DIR}/segments.csv)
  expect_match("${run_output}" "segments, [0-9]+ cuts" "trajex segment")
  string(REGEX MATCH "segments, ([0-9]+) cuts" _ "${run_output}")
  expect_match("${consumer}" "\ncuts ${CMAKE_MATCH_1}\n" "consumer segmentation")
endif()
if("trajex_ops" IN_LIST LIBRARIES)
  expect_match("${consumer}" "\nexaggerated frames ${frames}\n" "consumer ops")
endif()
if("trajex_batch" IN_LIST LIBRARIES)
  file(SHA256 ${TAKE} sha256)
  expect_match("${consumer}" "\nsha256 ${sha256}\n" "consumer batch")
endif()
if("trajex_vis" IN_LIST LIBRARIES)
  expect_match("${consumer}" "\nvis [0-9.]+ [0-9.]+ [0-9.]+\n" "consumer vis")
endif()

# A consumer asking for one component gets it and not the others; a missing one is an error.
file(WRITE ${WORK_DIR}/components/CMakeLists.txt [[
cmake_minimum_required(VERSION 3.25)
project(trajex_components LANGUAGES CXX)
find_package(trajex REQUIRED COMPONENTS core)
if(NOT TARGET trajex::core OR TARGET trajex::batch)
  message(FATAL_ERROR "COMPONENTS core loaded the wrong targets")
endif()
find_package(trajex QUIET COMPONENTS no_such_component)
if(trajex_FOUND)
  message(FATAL_ERROR "a missing component was found")
endif()
]])
run(${CMAKE_COMMAND} -G ${GENERATOR} -S ${WORK_DIR}/components -B ${WORK_DIR}/components/build
    -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})

# 4. pkg-config: the flags of trajex.pc compile and link the same program against trajex::core.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${PREFIX}/${LIBDIR}/pkgconfig)
run(${PKG_CONFIG} --cflags --libs trajex)
string(STRIP "${run_output}" pc_flags)
message(STATUS "pkg-config --cflags --libs trajex: ${pc_flags}")
separate_arguments(pc_args UNIX_COMMAND "${pc_flags}")
# trajex.pc names its folders relative to itself (prefix=${pcfiledir}/../..), so compare them
# as real paths.
list(GET pc_args 0 include_flag)
list(FIND pc_args -ltrajex_core at)
if(at LESS 1)
  message(FATAL_ERROR "trajex.pc: no -L before -ltrajex_core in ${pc_flags}")
endif()
math(EXPR at "${at} - 1")
list(GET pc_args ${at} lib_flag)
foreach(pair "${include_flag};-I;${INCLUDEDIR}" "${lib_flag};-L;${LIBDIR}")
  list(GET pair 0 flag)
  list(GET pair 1 kind)
  list(GET pair 2 dir)
  if(NOT flag MATCHES "^${kind}/")
    message(FATAL_ERROR "trajex.pc: expected ${kind}<folder>, got ${flag} in ${pc_flags}")
  endif()
  string(REGEX REPLACE "^${kind}" "" flag_dir "${flag}")
  file(REAL_PATH "${flag_dir}" flag_dir)
  file(REAL_PATH "${PREFIX}/${dir}" want_dir)
  if(NOT flag_dir STREQUAL want_dir)
    message(FATAL_ERROR "trajex.pc: ${kind}${flag_dir}, expected ${kind}${want_dir}")
  endif()
endforeach()
expect_match("${pc_flags}" "-I/usr/include/eigen3" "trajex.pc Cflags (Eigen)")
expect_match("${pc_flags}" "-ltrajex_core" "trajex.pc Libs")
run(${CXX_COMPILER} -std=c++20 -O1 ${SOURCE_DIR}/tests/install/consumer/main.cpp ${pc_args}
    -o ${WORK_DIR}/trajex_consumer_pc)
run(${WORK_DIR}/trajex_consumer_pc ${TAKE})
message(STATUS "pkg-config consumer:\n${run_output}")
expect_match("${run_output}" "^trajex ${VERSION}\njoints ${joints}\nframes ${frames}\n$"
             "pkg-config consumer")
