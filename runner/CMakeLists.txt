# The runner: a library (noisebench::runner) and the thin `noisebench`
# command over it.
#   src/commands/   one subcommand per file: a function taking the parsed
#                   options of the command (commands/<command>.hpp)
#   src/execution/  where runs execute: threads, forked children (--isolate),
#                   MPI ranks; Ctrl-C handling, progress, recording a run
#   src/main.cpp    the command line: parses into the options, calls the command
# Tests link the library and call the commands directly.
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

add_library(noisebench_runner STATIC
  src/commands/bench.cpp
  src/commands/check_components.cpp
  src/commands/check_plugin.cpp
  src/commands/commands.cpp
  src/commands/evaluate.cpp
  src/commands/export.cpp
  src/commands/info.cpp
  src/commands/merge.cpp
  src/commands/replay.cpp
  src/commands/report.cpp
  src/commands/run.cpp
  src/execution/distributed.cpp
  src/execution/executor.cpp
  src/execution/interrupt.cpp
  src/execution/isolate.cpp
  src/execution/progress.cpp
  src/execution/run_support.cpp)
add_library(noisebench::runner ALIAS noisebench_runner)
target_include_directories(noisebench_runner PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(noisebench_runner
  PUBLIC noisebench::core
  PRIVATE noisebench::reports fmt::fmt Threads::Threads)
target_compile_definitions(noisebench_runner PRIVATE
  NOISEBENCH_GIT_COMMIT="${NOISEBENCH_GIT_COMMIT}"
  NOISEBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# `run` under mpirun (src/execution/distributed.cpp) uses the MPI C API. CMake
# finds MPI's C component only in a project with the C language enabled; in a
# C++-only configuration the CXX component gives the same headers and library.
if(NOISEBENCH_WITH_MPI AND NOT MPI_C_FOUND)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_C_FOUND)
  target_link_libraries(noisebench_runner PRIVATE MPI::MPI_C)
  target_compile_definitions(noisebench_runner PRIVATE NOISEBENCH_HAVE_MPI=1)
  set_property(GLOBAL PROPERTY NOISEBENCH_RUNNER_HAS_MPI ON)
elseif(MPI_CXX_FOUND)
  target_link_libraries(noisebench_runner PRIVATE MPI::MPI_CXX)
  # The C API only: no deprecated C++ bindings.
  target_compile_definitions(noisebench_runner PRIVATE NOISEBENCH_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  set_property(GLOBAL PROPERTY NOISEBENCH_RUNNER_HAS_MPI ON)
endif()
# `noisebench bench` registers Google Benchmark benchmarks at run time and
# compares the functions plugin with raw inline calls of the same code.
target_link_libraries(noisebench_runner PRIVATE benchmark::benchmark)
if(TARGET noisebench_functions_impl)
  target_link_libraries(noisebench_runner PRIVATE noisebench_functions_impl)
  target_compile_definitions(noisebench_runner PRIVATE NOISEBENCH_HAVE_RAW_FUNCTIONS=1)
endif()

add_executable(noisebench src/main.cpp)
target_link_libraries(noisebench PRIVATE noisebench::runner CLI11::CLI11 fmt::fmt)
# The SDK library from the installed runner, for any CMAKE_INSTALL_BINDIR and
# CMAKE_INSTALL_LIBDIR.
file(RELATIVE_PATH noisebench_libdir_from_bindir "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set_target_properties(noisebench PROPERTIES INSTALL_RPATH "$ORIGIN/${noisebench_libdir_from_bindir}")
install(TARGETS noisebench RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
