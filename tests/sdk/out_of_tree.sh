#!/usr/bin/env bash
# out_of_tree.sh BUILD_DIR SOURCE_DIR
#
# What a third-party plugin author does, end to end, against a staged
# install: install the whole build into a temporary prefix, build
# examples/third_party_plugin with only that prefix on CMAKE_PREFIX_PATH,
# check its library with the installed `noisebench check-plugin`, run its
# matrix (example components mixed with bundled ones) with the installed
# runner, and check runs.jsonl (tests/sdk/check_runs.cmake).
#
# Needs a complete build of BUILD_DIR (scripts/build): `cmake --install`
# installs every target. Set NOISEBENCH_KEEP_TMP=1 to keep the work folder.
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
cmake=${NOISEBENCH_CMAKE:-cmake}
generator=${NOISEBENCH_CMAKE_GENERATOR:-}

tmp=$(mktemp -d "${TMPDIR:-/tmp}/noisebench-sdk.XXXXXX")
cleanup() { if [[ "${NOISEBENCH_KEEP_TMP:-0}" != 1 ]]; then rm -rf "$tmp"; else echo "kept $tmp"; fi; }
trap cleanup EXIT
fail() { echo "out_of_tree: $*" >&2; exit 1; }

prefix=$tmp/prefix
gen_args=()
[[ -n "$generator" ]] && gen_args=(-G "$generator")
example_build=$tmp/example
echo "== install $build -> $prefix"
"$cmake" --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log" >&2; fail "cmake --install failed: build everything first (scripts/build)"; }

for f in bin/noisebench include/noisebench/plugin.hpp lib/cmake/noisebench/noisebenchConfig.cmake \
         lib/cmake/noisebench/NoisebenchPlugin.cmake share/doc/noisebench/writing-plugins.md; do
  [[ -e "$prefix/$f" ]] || fail "the install has no $f"
done
ls "$prefix"/lib/libnoisebench.so.* >/dev/null 2>&1 || fail "the install has no versioned libnoisebench.so.*"
# The SDK alone: the host's headers (loader, matrix, results, the budgeted
# objective, assessment, execution) and its library are not installed.
for h in assessment evaluation execute loader matrix results; do
  [[ ! -e "$prefix/include/noisebench/$h.hpp" ]] || fail "the install has the host header include/noisebench/$h.hpp"
done
[[ -z $(ls "$prefix"/lib/*noisebench_core* 2>/dev/null) ]] || fail "the install has the host library"
[[ -n $(ls "$prefix"/lib/noisebench/plugins/*.so 2>/dev/null) ]] || fail "the install has no bundled plugins"

# The installed runner finds the bundled plugins by itself: no flag, no variable.
listed=$(env -u NOISEBENCH_PLUGIN_PATH "$prefix/bin/noisebench" list --brief)
for c in sphere gaussian random_search; do
  grep -q "^  $c " <<<"$listed" || fail "the installed runner does not list '$c' without flags:
$listed"
done

echo "== every installed header compiles against the installed SDK alone"
# One translation unit including every installed header: an SDK header that
# needed a host header (not installed) would fail here.
headers=$tmp/headers
mkdir -p "$headers"
{
  echo 'cmake_minimum_required(VERSION 3.25)'
  echo 'project(noisebench_sdk_headers LANGUAGES CXX)'
  echo 'find_package(noisebench REQUIRED)'
  echo 'add_library(sdk_headers OBJECT all.cpp)'
  echo 'target_link_libraries(sdk_headers PRIVATE noisebench::sdk)'
  echo 'if(TARGET noisebench::core)'
  echo '  message(FATAL_ERROR "the installed package defines the host target noisebench::core")'
  echo 'endif()'
  # The package's paths point into this prefix, not where its dependencies live.
  echo 'foreach(v noisebench_INCLUDE_DIR noisebench_LIBRARY_DIR noisebench_EXECUTABLE noisebench_PLUGIN_DIR)'
  echo '  string(FIND "${${v}}" "${EXPECTED_PREFIX}/" at)'
  echo '  if(NOT at EQUAL 0)'
  echo '    message(FATAL_ERROR "${v} is ${${v}}, not under the install prefix ${EXPECTED_PREFIX}")'
  echo '  endif()'
  echo 'endforeach()'
  echo 'if(NOT EXISTS "${noisebench_EXECUTABLE}" OR NOT IS_DIRECTORY "${noisebench_PLUGIN_DIR}")'
  echo '  message(FATAL_ERROR "noisebench_EXECUTABLE or noisebench_PLUGIN_DIR does not exist")'
  echo 'endif()'
} >"$headers/CMakeLists.txt"
(cd "$prefix/include" && find noisebench -name '*.hpp' | sort | sed 's/.*/#include <&>/') >"$headers/all.cpp"
grep -q 'noisebench/plugin/entry.hpp' "$headers/all.cpp" || fail "the install has no include/noisebench/plugin/entry.hpp"
"$cmake" -S "$headers" -B "$headers/build" "${gen_args[@]}" -DCMAKE_PREFIX_PATH="$prefix" -DEXPECTED_PREFIX="$prefix" \
  >"$tmp/headers.log" 2>&1 && "$cmake" --build "$headers/build" >>"$tmp/headers.log" 2>&1 ||
  { cat "$tmp/headers.log" >&2; fail "the installed SDK headers do not compile on their own"; }

echo "== configure and build examples/third_party_plugin against the install"
# Only the staged prefix: the source and build trees must not be needed.
"$cmake" -S "$source/examples/third_party_plugin" -B "$example_build" "${gen_args[@]}" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_INSTALL_PREFIX="$tmp/user" \
  >"$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log" >&2; fail "configuring the example failed"; }
"$cmake" --build "$example_build" -j 2 >"$tmp/build.log" 2>&1 ||
  { cat "$tmp/build.log" >&2; fail "building the example failed"; }
lib=$example_build/libnoisebench_example.so
[[ -f "$lib" ]] || fail "the example build produced no $lib"
if grep -q "$build" "$example_build/CMakeCache.txt"; then fail "the example build refers to the build tree $build"; fi

# Of the plugin's own code only the entry symbol is exported (hidden
# visibility from noisebench_add_plugin; header-only dependencies may export
# a few unique symbols of their own).
if command -v nm >/dev/null 2>&1; then
  exported=$(nm -D --defined-only "$lib" | awk '{print $3}' | grep -E 'noisebench|example' || true)
  [[ "$exported" == "noisebench_plugin_entry" ]] || fail "the example exports more than its entry symbol:
$exported"
fi

# Installing the example puts it in lib/noisebench/plugins under its own prefix.
"$cmake" --install "$example_build" >/dev/null
[[ -f "$tmp/user/lib/noisebench/plugins/libnoisebench_example.so" ]] ||
  fail "the example did not install to <prefix>/lib/noisebench/plugins"

echo "== check-plugin on the example"
"$prefix/bin/noisebench" check-plugin "$lib" | tee "$tmp/check.log"

echo "== run the example matrix with the installed runner"
NOISEBENCH_PLUGIN_PATH="$example_build" "$prefix/bin/noisebench" -q run \
  "$source/examples/third_party_plugin/matrix.json" --out "$tmp/results" ||
  fail "the example matrix did not run cleanly"
"$cmake" -DRUNS="$tmp/results/runs.jsonl" -P "$source/tests/sdk/check_runs.cmake"
echo "out_of_tree: ok"
