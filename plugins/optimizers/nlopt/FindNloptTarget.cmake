# Sets NOISEBENCH_NLOPT_TARGET to an imported NLopt target, preferring the C++
# build (NLopt::nlopt_cxx), or leaves it empty when NLopt is not installed.
# Shared by the plugin and its tests so that both link the same library.
if(NOT TARGET NLopt::nlopt_cxx AND NOT TARGET NLopt::nlopt)
  # Both Debian packages install a config called NLopt, in .../cmake/nlopt and
  # .../cmake/nlopt_cxx. Searching the matching folders in descending name
  # order finds nlopt_cxx first. NLopt_DIR still overrides the search.
  set(_nb_sort_order "${CMAKE_FIND_PACKAGE_SORT_ORDER}")
  set(_nb_sort_direction "${CMAKE_FIND_PACKAGE_SORT_DIRECTION}")
  set(CMAKE_FIND_PACKAGE_SORT_ORDER NAME)
  set(CMAKE_FIND_PACKAGE_SORT_DIRECTION DEC)
  find_package(NLopt 2.4 CONFIG QUIET)
  set(CMAKE_FIND_PACKAGE_SORT_ORDER "${_nb_sort_order}")
  set(CMAKE_FIND_PACKAGE_SORT_DIRECTION "${_nb_sort_direction}")
endif()
if(TARGET NLopt::nlopt_cxx)
  set(NOISEBENCH_NLOPT_TARGET NLopt::nlopt_cxx)
elseif(TARGET NLopt::nlopt)
  set(NOISEBENCH_NLOPT_TARGET NLopt::nlopt)
else()
  set(NOISEBENCH_NLOPT_TARGET "")
endif()
