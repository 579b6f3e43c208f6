# libFuzzer harness for the glTF importer, in the sanitized build (preset asan: clang, TANGIBLE_FUZZ=ON), linked
# with tangible_io as that build compiles it (ASan, UBSan and libFuzzer's coverage instrumentation).
# Run: build-asan/tests/fuzz/fuzz_gltf_import -dict=tests/fuzz/gltf.dict CORPUS_DIR SEED_DIRS...
add_executable(fuzz_gltf_import gltf_import_fuzzer.cpp)
target_link_libraries(fuzz_gltf_import PRIVATE tangible_io)
target_link_options(fuzz_gltf_import PRIVATE -fsanitize=fuzzer)
