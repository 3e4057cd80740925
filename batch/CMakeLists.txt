# trajex::batch — whole libraries of takes through one operation: on one machine with TBB, and
# across machines with MPI when OpenMPI is found.
#
# Two builds of the same sources. trajex_batch, linked into the `trajex` program and installed,
# has every op but render and runs on one machine: it loads neither VTK nor MPI, which cost
# every command some 50 ms of start-up. trajex_batch_full adds the render op (VTK) and the MPI
# runner, for `trajex-full`, the program `trajex` hands such batches to (cli/src/full_program.h).
set(TRAJEX_BATCH_SOURCES src/jobs.cpp src/run.cpp)
# SHA-256 of inputs for --resume, from libcrypto opened when a batch first hashes a file (linked,
# it added 3 ms to the start of every trajex command): its headers at build time, its soname
# (libcrypto.so.3; 1.1 before OpenSSL 3) at run time.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
string(REGEX MATCH "^([0-9]+)\\.([0-9]+)" _trajex_openssl_version "${OPENSSL_VERSION}")
if(CMAKE_MATCH_1 GREATER_EQUAL 3)
  set(TRAJEX_LIBCRYPTO_SONAME "libcrypto.so.${CMAKE_MATCH_1}")
else()
  set(TRAJEX_LIBCRYPTO_SONAME "libcrypto.so.${CMAKE_MATCH_1}.${CMAKE_MATCH_2}")
endif()
function(trajex_batch_use_libcrypto target)
  target_include_directories(${target} PRIVATE ${OPENSSL_INCLUDE_DIR})
  target_compile_definitions(${target} PRIVATE TRAJEX_LIBCRYPTO_SONAME="${TRAJEX_LIBCRYPTO_SONAME}")
  target_link_libraries(${target} PRIVATE ${CMAKE_DL_LIBS})
endfunction()

add_library(trajex_batch ${TRAJEX_BATCH_SOURCES})
add_library(trajex::batch ALIAS trajex_batch)
target_link_libraries(trajex_batch
  PUBLIC trajex::core trajex::segmentation
  PRIVATE trajex::ops TBB::tbb nlohmann_json::nlohmann_json)
trajex_batch_use_libcrypto(trajex_batch)
trajex_set_warnings(trajex_batch)
trajex_install_library(trajex_batch)

set(TRAJEX_BATCH_HAS_MPI OFF)
if(TRAJEX_MPI AND MPI_C_FOUND)
  set(TRAJEX_BATCH_HAS_MPI ON)
endif()
if(TARGET trajex_vis OR TRAJEX_BATCH_HAS_MPI)
  add_library(trajex_batch_full STATIC ${TRAJEX_BATCH_SOURCES})
  target_include_directories(trajex_batch_full PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(trajex_batch_full
    PUBLIC trajex::core trajex::segmentation
    PRIVATE trajex::ops TBB::tbb nlohmann_json::nlohmann_json)
  trajex_batch_use_libcrypto(trajex_batch_full)
  if(TARGET trajex_vis)
    target_link_libraries(trajex_batch_full PRIVATE trajex::vis)
    target_compile_definitions(trajex_batch_full PRIVATE TRAJEX_BATCH_HAS_VIS=1)
  endif()
  # MPI's C bindings (Debian's OpenMPI comes with VTK); without MPI, batches run on one machine.
  if(TRAJEX_BATCH_HAS_MPI)
    target_sources(trajex_batch_full PRIVATE src/mpi_runner.cpp)
    target_link_libraries(trajex_batch_full PRIVATE MPI::MPI_C)
    target_compile_definitions(trajex_batch_full PUBLIC TRAJEX_HAS_MPI=1)
    # The C API only: OpenMPI's mpi.h pulls in the removed C++ bindings otherwise.
    target_compile_definitions(trajex_batch_full PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  endif()
  trajex_set_warnings(trajex_batch_full)
endif()
