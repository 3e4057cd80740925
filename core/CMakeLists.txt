# trajex::core — the motion model, readers/writers, kinematics. Depends on Eigen only.
add_library(trajex_core
  src/error.cpp
  src/limits.cpp
  src/huge_pages.cpp
  src/rotation.cpp
  src/skeleton.cpp
  src/motion.cpp
  src/sincos_batch.cpp
  src/kinematics.cpp
  src/joint_names.cpp
  src/output_units.cpp
  src/bvh_layout.cpp
  src/log_kernel.cpp
  src/convolution.cpp
  src/trajectory_filter.cpp
  src/endpoint_fit.cpp
  src/tree_block_cholesky.cpp
  src/ik.cpp
  src/retarget.cpp
  src/body.cpp
  src/surface_filter.cpp
  src/motion_join.cpp
  src/io/text.cpp
  src/io/atomic_file.cpp
  src/io/bvh_reader.cpp
  src/io/bvh_writer.cpp
  src/io/gltf_writer.cpp
  src/io/take_writer.cpp
  src/io/surface_files.cpp
  src/io/asf_reader.cpp
  src/io/amc_reader.cpp
  src/io/reader.cpp
  src/io/positions_csv.cpp
  src/io/positions_npy.cpp
  src/io/trajectories_file.cpp
  src/io/csv.cpp
)
add_library(trajex::core ALIAS trajex_core)
# The batch sines and cosines of decoding (src/sincos_batch.cpp) call glibc's vector math
# library, which <math.h> declares (on x86-64) under -ffast-math; the flag is for that one file
# only (it is not a link option, so the process's floating-point mode is left alone).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(sincos_options -fopenmp-simd)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    list(APPEND sincos_options -ffast-math)
    target_link_libraries(trajex_core PRIVATE mvec)
  endif()
  set_source_files_properties(src/sincos_batch.cpp PROPERTIES COMPILE_OPTIONS "${sincos_options}")
endif()
# trajex/core/version.h: the version from project(), for --version and the package files.
configure_file(src/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/trajex/core/version.h @ONLY)
# TBB runs long takes' IK in parallel chunks of frames.
target_link_libraries(trajex_core PUBLIC Eigen3::Eigen PRIVATE TBB::tbb)
# glTF export: tinygltf (Debian's shared libtinygltf) writes the container, nlohmann-json (which
# tinygltf's JSON is) makes names valid UTF-8.
target_link_libraries(trajex_core PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
# The convolution's FFTs run on FFTW when it is there (several times faster than Eigen's built-in
# kissfft on long takes); the results agree either way. FFTW is GPL-2+: set TRAJEX_FFTW=OFF
# for a build without it.
option(TRAJEX_FFTW "Use FFTW for the convolution FFTs (else Eigen's built-in kissfft)" ON)
if(TRAJEX_FFTW)
  find_path(FFTW3_INCLUDE_DIR fftw3.h)
  find_library(FFTW3_LIBRARY fftw3)
  trajex_require(FFTW3_LIBRARY libfftw3-dev "FFTW 3 (or configure with -DTRAJEX_FFTW=OFF)")
  target_compile_definitions(trajex_core PRIVATE TRAJEX_USE_FFTW)
  target_include_directories(trajex_core PRIVATE ${FFTW3_INCLUDE_DIR})
  # fftw3_threads for fftw_make_planner_thread_safe: takes are filtered on several threads.
  find_library(FFTW3_THREADS_LIBRARY fftw3_threads)
  trajex_require(FFTW3_THREADS_LIBRARY libfftw3-dev "FFTW 3 threads")
  find_package(Threads REQUIRED)
  target_link_libraries(trajex_core PRIVATE ${FFTW3_THREADS_LIBRARY} ${FFTW3_LIBRARY} Threads::Threads)
endif()
# In the sanitizer build, UBSan's checks on every Eigen access keep clang from inlining the IK
# solver's 3×3 block algebra: its factorisation ran 18× slower than in the release build (ASan
# alone: 1.3×), and a scene test with a contact took 159 s instead of 6. The solver's two files
# are built with ASan only; every other file, and every test, keeps both.
if(TRAJEX_SANITIZE)
  set_source_files_properties(src/ik.cpp src/tree_block_cholesky.cpp PROPERTIES COMPILE_OPTIONS
                              -fno-sanitize=undefined)
endif()
target_compile_features(trajex_core PUBLIC cxx_std_20)
trajex_set_warnings(trajex_core)
trajex_install_library(trajex_core)

add_subdirectory(scene)

# trajex.pc for pkg-config users of the core library. Paths are relative to the .pc file, so the
# package works from whatever prefix `cmake --install --prefix` put it under.
set(TRAJEX_PC_REQUIRES "eigen3 tbb tinygltf")
set(TRAJEX_PC_LIBS "")
if(TRAJEX_FFTW)
  string(APPEND TRAJEX_PC_REQUIRES " fftw3")
  set(TRAJEX_PC_LIBS "-lfftw3_threads -pthread")
endif()
if(TRAJEX_SANITIZE)
  string(APPEND TRAJEX_PC_LIBS " -fsanitize=address,undefined")
endif()
set(pc_dir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE ${pc_dir})
  set(TRAJEX_PC_PREFIX ${CMAKE_INSTALL_PREFIX})
  set(TRAJEX_PC_LIBDIR ${CMAKE_INSTALL_FULL_LIBDIR})
  set(TRAJEX_PC_INCLUDEDIR ${CMAKE_INSTALL_FULL_INCLUDEDIR})
else()
  file(RELATIVE_PATH up /prefix/${pc_dir} /prefix)
  string(REGEX REPLACE "/$" "" up "${up}")
  set(TRAJEX_PC_PREFIX "\${pcfiledir}/${up}")
  set(TRAJEX_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(TRAJEX_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/trajex.pc.in ${PROJECT_BINARY_DIR}/package/trajex.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/package/trajex.pc DESTINATION ${pc_dir})
