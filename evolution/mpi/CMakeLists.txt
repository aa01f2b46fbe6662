# The ranks of `mpirun -np N evolve`: rank 0's evaluator and the other ranks' service.
add_library(gaitlab_evolution_mpi mpi_evaluator.cc wire.cc)
target_link_libraries(gaitlab_evolution_mpi PUBLIC gaitlab_evolution PRIVATE MPI::MPI_CXX)
# GAITLAB_MPI: the programs that link this library can run under mpirun.
target_compile_definitions(gaitlab_evolution_mpi PUBLIC GAITLAB_MPI=1)
