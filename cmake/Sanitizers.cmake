# Sanitizer and fuzzing builds (docs/hardening.md).
#
#   -DNOISEBENCH_SANITIZE=address,undefined   AddressSanitizer + UBSan on every target
#   -DNOISEBENCH_SANITIZE=thread              ThreadSanitizer (the threaded runner)
#   -DNOISEBENCH_FUZZ=ON                      the libFuzzer targets of tests/fuzz (clang only);
#                                             implies address,undefined unless another set is given
#
# scripts/sanitize and scripts/fuzz configure separate build directories with these.
set(NOISEBENCH_SANITIZE "" CACHE STRING "sanitizers for every target: address,undefined or thread (empty: none)")
option(NOISEBENCH_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

if(NOISEBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NOISEBENCH_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT NOISEBENCH_SANITIZE)
    set(NOISEBENCH_SANITIZE "address,undefined" CACHE STRING "" FORCE)
  endif()
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(NOISEBENCH_SANITIZE)
  if(NOISEBENCH_SANITIZE MATCHES "thread" AND NOISEBENCH_SANITIZE MATCHES "address")
    message(FATAL_ERROR "NOISEBENCH_SANITIZE: thread cannot be combined with address, got ${NOISEBENCH_SANITIZE}")
  endif()
  # vptr checks misfire on types shared across dlopen'ed plugins; every other
  # UBSan check stays on and aborts at the first report.
  add_compile_options(-fsanitize=${NOISEBENCH_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${NOISEBENCH_SANITIZE})
  if(NOISEBENCH_SANITIZE MATCHES "address")
    # Under AddressSanitizer Eigen stops counting on malloc's 16-byte
    # alignment and allocates its own way, while uninstrumented code (libpagmo,
    # a plugin built against an installed SDK) allocates the usual way: an
    # Eigen object made on one side and freed on the other is then freed
    # wrongly. The usual way on both sides (AddressSanitizer's malloc aligns
    # to 16 bytes, as glibc's does).
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
  if(NOISEBENCH_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize=vptr -fno-sanitize-recover=undefined)
    add_link_options(-fno-sanitize=vptr)
  endif()
endif()
