# libFuzzer targets (built only with -DNOISEBENCH_FUZZ=ON; scripts/fuzz runs them).
#   fuzz_matrix  a matrix file: depth-limited parse, then the whole validation
#                and expansion against the bundled plugins
#   fuzz_store   the store reader: runs.jsonl lines, cells.json + matrix.json
#                layouts, trace CSVs, manifest fields (first byte picks which)
#   fuzz_schema  the checks the loader applies to a plugin descriptor's
#                component schema, then parameters checked and resolved against it
# Seed corpora: tests/fuzz/corpus/<target>/ (from examples/ and tests/), plus
# any crash found, kept as a regression input.
if(NOT NOISEBENCH_FUZZ)
  return()
endif()

foreach(target fuzz_matrix fuzz_store fuzz_schema)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE noisebench::core fmt::fmt)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE NOISEBENCH_FUZZ_PLUGIN_DIR="${NOISEBENCH_PLUGIN_OUTPUT_DIRECTORY}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
endforeach()
# The matrix target validates against the basic plugins (problems, noise, an optimizer).
add_dependencies(fuzz_matrix noisebench_functions noisebench_gaussian noisebench_random_search)

# Every corpus input (the seeds and the kept crashes) runs once as a test.
foreach(target fuzz_matrix fuzz_store fuzz_schema)
  add_test(NAME ${target}_corpus
           COMMAND ${target} -runs=0 "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}")
endforeach()
