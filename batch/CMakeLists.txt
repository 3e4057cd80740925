# trajex::batch — whole libraries of takes through one operation: on one machine with TBB, and
# across machines with MPI when OpenMPI is found.
add_library(trajex_batch src/jobs.cpp src/run.cpp)
add_library(trajex::batch ALIAS trajex_batch)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of inputs for --resume
target_link_libraries(trajex_batch
  PUBLIC trajex::core trajex::segmentation
  PRIVATE trajex::ops TBB::tbb OpenSSL::Crypto nlohmann_json::nlohmann_json)
if(TARGET trajex_vis)
  target_link_libraries(trajex_batch PRIVATE trajex::vis)
  target_compile_definitions(trajex_batch PRIVATE TRAJEX_BATCH_HAS_VIS=1)
endif()
# MPI's C bindings (Debian's OpenMPI comes with VTK); without MPI, batches run on one machine.
if(TRAJEX_MPI AND MPI_C_FOUND)
  target_sources(trajex_batch PRIVATE src/mpi_runner.cpp)
  target_link_libraries(trajex_batch PRIVATE MPI::MPI_C)
  target_compile_definitions(trajex_batch PUBLIC TRAJEX_HAS_MPI=1)
  # The C API only: OpenMPI's mpi.h pulls in the removed C++ bindings otherwise.
  target_compile_definitions(trajex_batch PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
trajex_set_warnings(trajex_batch)
trajex_install_library(trajex_batch)
