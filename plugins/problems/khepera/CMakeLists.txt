# The Khepera obstacle-avoidance task (docs/khepera.md).
#
# Four targets, so that tests and benchmarks can call the classes directly:
#   noisebench_khepera_sim      the simulator alone (sim/): arena, sensors,
#                               controllers, motors, episodes, and the lanes
#                               engine (several episodes per SIMD vector,
#                               xsimd); needs only the SDK's header-only Rng
#   noisebench_khepera_problem  the `khepera` Problem on top of it
#   noisebench_khepera          the plugin library (the registration only)
#   noisebench_khepera_previous the simulator of earlier releases (previous/),
#                               for the tests (bit-identity of the instant
#                               motor model) and bench_khepera (speed ratio);
#                               not part of the plugin
# The static libraries are position independent (they end up in a MODULE) and
# built with hidden visibility, so the plugin still exports only its entry symbol.

add_library(noisebench_khepera_sim STATIC
  sim/src/controller.cpp
  sim/src/geometry.cpp
  sim/src/lanes.cpp
  sim/src/lanes_avx2.cpp
  sim/src/lanes_avx512.cpp
  sim/src/lanes_sse2.cpp
  sim/src/simulator.cpp)
target_include_directories(noisebench_khepera_sim PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/sim/include")
target_link_libraries(noisebench_khepera_sim PUBLIC noisebench::sdk)
target_include_directories(noisebench_khepera_sim PRIVATE "${XSIMD_INCLUDE_DIR}")
target_compile_features(noisebench_khepera_sim PUBLIC cxx_std_20)
# sqrt and exp need not set errno here (nothing reads it): the compiler may
# then use the sqrt instruction inline. Values are unchanged.
target_compile_options(noisebench_khepera_sim PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)
# The lanes engine's AVX2 and AVX-512 loops, chosen at run time
# (sim/src/lanes.cpp): only these files are compiled for those instruction
# sets, so the library still runs on any x86-64. Every lanes loop is built
# without contraction into fused multiply-adds (AVX-512F has its own), which
# would round differently from the SSE2 loop.
set_source_files_properties(sim/src/lanes_sse2.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(sim/src/lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off")
  # GCC 12 warns of "maybe uninitialized" variables inside its own
  # avx512fintrin.h (the undefined-value idiom of its intrinsics).
  set_source_files_properties(sim/src/lanes_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mno-fma;-ffp-contract=off;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
endif()

add_library(noisebench_khepera_previous STATIC EXCLUDE_FROM_ALL previous/src/simulator.cpp)
target_include_directories(noisebench_khepera_previous PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/previous/include")
target_link_libraries(noisebench_khepera_previous PUBLIC noisebench_khepera_sim)
target_compile_options(noisebench_khepera_previous PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)

add_library(noisebench_khepera_problem STATIC src/problem.cpp)
target_include_directories(noisebench_khepera_problem PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(noisebench_khepera_problem PUBLIC noisebench_khepera_sim noisebench::sdk Eigen3::Eigen)

set_target_properties(noisebench_khepera_sim noisebench_khepera_problem PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

noisebench_add_plugin(noisebench_khepera
  SOURCES src/plugin.cpp
  LIBRARIES noisebench_khepera_problem noisebench_khepera_sim)
