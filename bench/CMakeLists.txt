# Google Benchmark programs, one folder per area (bench/<area>/CMakeLists.txt).
# Programs land in <build>/bench/bin; scripts/bench runs them all.
function(noisebench_add_benchmark name)
  cmake_parse_arguments(NBB "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${NBB_SOURCES})
  target_link_libraries(${name} PRIVATE noisebench::core benchmark::benchmark ${NBB_LIBRARIES})
  target_compile_definitions(${name} PRIVATE NOISEBENCH_BENCH_PLUGIN_DIR="${NOISEBENCH_PLUGIN_OUTPUT_DIRECTORY}")
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench/bin")
  add_dependencies(${name} noisebench_all_plugins)
endfunction()

file(GLOB _bench_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _bench_dirs)
foreach(dir IN LISTS _bench_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
