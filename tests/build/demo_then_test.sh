#!/usr/bin/env bash
# The README's order on one build folder: `./build.sh demo` configures it, then `./build.sh test` must
# configure it with the tests on (CMake keeps cached options, so every option a mode relies on is set by
# its preset in CMakePresets.json). Configures a scratch folder both ways and checks that the tests are
# enabled after the second. Usage: demo_then_test.sh SOURCE_DIR SCRATCH_DIR
set -euo pipefail
src=$1 dir=$2
rm -rf "$dir"
cd "$src"
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$dir/CMakeCache.txt"; }
cmake --preset demo -B "$dir" > "$dir.demo.log" 2>&1 || { cat "$dir.demo.log"; exit 1; }
[ "$(cache_value BUILD_TESTING)" = OFF ] || { echo "demo preset: BUILD_TESTING is not OFF"; exit 1; }
cmake --preset test -B "$dir" > "$dir.test.log" 2>&1 || { cat "$dir.test.log"; exit 1; }
for option in BUILD_TESTING TANGIBLE_BUILD_APP TANGIBLE_BUILD_BENCH TANGIBLE_BUILD_FIRMWARE; do
  [ "$(cache_value $option)" = ON ] || { echo "test preset after demo: $option is '$(cache_value $option)', not ON"; exit 1; }
done
for module in core io hw render app; do
  grep -q "test_$module" "$dir/tests/CTestTestfile.cmake" ||
    { echo "test preset after demo: test_$module is not registered with ctest"; exit 1; }
done
echo "demo then test: tests enabled (BUILD_TESTING=ON, test_core..test_app registered)"
rm -rf "$dir" "$dir.demo.log" "$dir.test.log"
