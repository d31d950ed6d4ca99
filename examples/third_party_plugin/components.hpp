// The two components of the example library. Each source file defines one
// component and a function adding it to the library's descriptor; the entry
// block (NOISEBENCH_PLUGIN, at the end of rotated_ellipsoid.cpp) calls both.
#pragma once

#include <noisebench/plugin.hpp>

namespace example {

/// Adds the (1+1)-ES optimizer `one_plus_one_es`.
void add_one_plus_one_es(noisebench::PluginBuilder& plugin);

/// Adds the problem `rotated_ellipsoid`.
void add_rotated_ellipsoid(noisebench::PluginBuilder& plugin);

}  // namespace example
