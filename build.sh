#!/usr/bin/env bash
# Tangible set-up: install what is missing (Debian 12 / Ubuntu), build, and run.
#   ./build.sh demo   install, build (Release), run the main job on the bundled demo dragon
#   ./build.sh test   install, build, run all tests (plus an AddressSanitizer/UBSan build of the library tests
#                     and short fuzz runs of the parsers in it)
# Both are idempotent: a second run installs nothing and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")"
mode=${1:-}
case "$mode" in demo|test) ;; *) echo "usage: $0 demo|test" >&2; exit 2 ;; esac

# Packages: build tools, libraries (glTF decoders: Draco, meshoptimizer), the UI font, offscreen GL, firmware
# toolchains and emulators (STM32: arm-none-eabi + qemu; DIY AVR part: gcc-avr + simavr, and arduino-core-avr for
# the stk500v2 bootloader image of the boot test's negative check), test tools.
PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache git
  libeigen3-dev libcgal-dev coinor-libcbc-dev
  libtinygltf-dev nlohmann-json3-dev libglm-dev libstb-dev
  libglfw3-dev libimgui-dev libgl-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
  libserialport-dev libcli11-dev catch2 libbenchmark-dev
  libdraco-dev libmeshoptimizer-dev fonts-dejavu-core
  clang libclang-rt-14-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-system-arm
  gcc-avr avr-libc simavr libsimavr-dev arduino-core-avr
  xvfb xauth python3 python3-numpy chromium
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js + npm (for the Khronos glTF-Validator): Debian's, unless a Node.js with npm is already there.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc)
# Every option a mode relies on is set by its preset (CMakePresets.json), never left to the cache: the demo
# and the test mode share build/, and an option cached by one must not leak into the other.
configure() {  # configure <preset>
  cmake --preset "$1" >/dev/null
}
# run_ctest <dir> <modules...> [-- ctest args]: fails when no test is found, a test fails, or ctest ran fewer
# tests than the module binaries hold (tests/check_test_count.py asks each binary for its own list).
run_ctest() {
  local dir=$1; shift
  local modules=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do modules+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  local status=0
  (cd "$dir" && ctest -j "$jobs" --no-tests=error --output-on-failure --output-junit ctest-junit.xml "$@") ||
    status=$?
  python3 tests/check_test_count.py ${TEST_SPEC:+"--spec=$TEST_SPEC"} "$dir/ctest-junit.xml" "$dir" "${modules[@]}" ||
    status=1
  return $status
}

if [ "$mode" = demo ]; then
  configure demo
  cmake --build build -j "$jobs" --target tangible
  exec ./build/app/tangible
fi

# test: the Khronos glTF-Validator goes into a project-local folder (tests/validator/node_modules).
if [ -f tests/validator/package.json ] && [ ! -d tests/validator/node_modules/gltf-validator ]; then
  (cd tests/validator && npm install --no-audit --no-fund --loglevel=error)
fi
# test: three.js with @pixiv/three-vrm and @pixiv/three-vrm-animation for the VRM round trip (tests/vrm).
if [ -f tests/vrm/package.json ] && [ ! -d tests/vrm/node_modules/@pixiv/three-vrm-animation ]; then
  (cd tests/vrm && npm install --no-audit --no-fund --loglevel=error)
fi
echo "== Release build and tests"
configure test
cmake --build build -j "$jobs"
run_ctest build core io hw render app -- --timeout 600

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build (clang): the library tests and the fuzzers"
# The application's own tests (end-to-end runs of the tangible executable, the window under xvfb) run in the
# Release suite above; the sanitizers check the libraries they drive, where the algorithms and parsers live.
# One build serves both: the libFuzzer harnesses link the same sanitized libraries (with coverage
# instrumentation). -g1: line tables only, enough for the sanitizers' stack traces.
configure asan
cmake --build build-asan -j "$jobs" --target test_core test_io test_hw test_render fuzz_decoder fuzz_gltf_import
# Tests tagged [release] (algorithm results on corpus-sized data) are registered in the Release suite only.
TEST_SPEC="~[release]" ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 run_ctest build-asan core io hw render -- \
  --timeout 900 -LE nosan

echo "== short fuzz runs (libFuzzer): protocol decoder and glTF importer, 20 s each"
mkdir -p build-asan/corpus-decoder build-asan/corpus-gltf build-asan/seeds-gltf
fuzz() {  # fuzz <name> <libFuzzer arguments...>: the log goes to build-asan/<name>.log, its tail to the terminal
  local name=$1; shift
  if ! "build-asan/$@" > "build-asan/$name.log" 2>&1; then
    tail -40 "build-asan/$name.log"; echo "fuzzing $name found a failure (build-asan/$name.log)" >&2; return 1
  fi
  grep -E "^Done|stat::number_of_executed_units" "build-asan/$name.log" | tail -1 | sed "s/^/  $name: /"
}
fuzz decoder hw/fuzz_decoder -max_total_time=20 -print_final_stats=1 -artifact_prefix=build-asan/ \
  build-asan/corpus-decoder hw/fuzz/corpus
if [ -d ../shared/corpus ]; then
  cp -f ../shared/corpus/bad-inputs/assimp_*/*.gltf ../shared/corpus/bad-inputs/AnimatedMorphCube_noskin/*.glb \
    ../shared/corpus/RiggedSimple/*.glb ../shared/corpus/RiggedFigure/*.glb build-asan/seeds-gltf/ 2>/dev/null || true
fi
fuzz gltf_import tests/fuzz/fuzz_gltf_import -dict=tests/fuzz/gltf.dict -max_len=60000 -timeout=10 \
  -rss_limit_mb=2048 -max_total_time=20 -print_final_stats=1 -artifact_prefix=build-asan/ \
  build-asan/corpus-gltf build-asan/seeds-gltf tests/fuzz/seeds
echo "== all tests passed"
