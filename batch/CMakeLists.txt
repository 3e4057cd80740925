# trajex::batch — whole libraries of takes through one operation: on one machine with TBB, and
# across machines with MPI when OpenMPI is found.
#
# Two builds of the same sources. trajex_batch, linked into the `trajex` program and installed,
# has every op but render and runs on one machine: it loads neither VTK nor MPI, which cost
# every command some 50 ms of start-up. trajex_batch_full adds the render op (VTK) and the MPI
# runner, for `trajex-full`, the program `trajex` hands such batches to (cli/src/full_program.h).
set(TRAJEX_BATCH_SOURCES src/jobs.cpp src/run.cpp)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of inputs for --resume

add_library(trajex_batch ${TRAJEX_BATCH_SOURCES})
add_library(trajex::batch ALIAS trajex_batch)
target_link_libraries(trajex_batch
  PUBLIC trajex::core trajex::segmentation
  PRIVATE trajex::ops TBB::tbb OpenSSL::Crypto nlohmann_json::nlohmann_json)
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
    PRIVATE trajex::ops TBB::tbb OpenSSL::Crypto nlohmann_json::nlohmann_json)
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
