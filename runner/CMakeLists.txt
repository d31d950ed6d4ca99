# The `noisebench` command. Each subcommand lives in its own source file
# (src/<command>.cpp) and registers itself from main.cpp.
find_package(Git QUIET)
set(NOISEBENCH_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse HEAD
                  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                  OUTPUT_VARIABLE _commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  if(_rc EQUAL 0)
    set(NOISEBENCH_GIT_COMMIT "${_commit}")
  endif()
endif()

file(GLOB _runner_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_executable(noisebench ${_runner_sources})
target_include_directories(noisebench PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(noisebench PRIVATE noisebench::core noisebench::reports CLI11::CLI11 fmt::fmt Threads::Threads)
target_compile_definitions(noisebench PRIVATE
  NOISEBENCH_GIT_COMMIT="${NOISEBENCH_GIT_COMMIT}"
  NOISEBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# `run` under mpirun (src/distributed.cpp) uses the MPI C API. CMake finds
# MPI's C component only in a project with the C language enabled; in a
# C++-only configuration the CXX component gives the same headers and library.
if(NOISEBENCH_WITH_MPI AND NOT MPI_C_FOUND)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_C_FOUND)
  target_link_libraries(noisebench PRIVATE MPI::MPI_C)
  target_compile_definitions(noisebench PRIVATE NOISEBENCH_HAVE_MPI=1)
  set_property(GLOBAL PROPERTY NOISEBENCH_RUNNER_HAS_MPI ON)
elseif(MPI_CXX_FOUND)
  target_link_libraries(noisebench PRIVATE MPI::MPI_CXX)
  # The C API only: no deprecated C++ bindings.
  target_compile_definitions(noisebench PRIVATE NOISEBENCH_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  set_property(GLOBAL PROPERTY NOISEBENCH_RUNNER_HAS_MPI ON)
endif()
# `noisebench bench` registers Google Benchmark benchmarks at run time and
# compares the functions plugin with raw inline calls of the same code.
target_link_libraries(noisebench PRIVATE benchmark::benchmark)
if(TARGET noisebench_functions_impl)
  target_link_libraries(noisebench PRIVATE noisebench_functions_impl)
  target_compile_definitions(noisebench PRIVATE NOISEBENCH_HAVE_RAW_FUNCTIONS=1)
endif()
set_target_properties(noisebench PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS noisebench RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
