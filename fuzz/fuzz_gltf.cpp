// libFuzzer target: the glTF / GLB reader. No base folder: external buffers are never
// read, so the fuzzer cannot make it open files.
#include "fuzz_common.h"
#include "io/gltf_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return bodyskel::fuzz::run(data, size, [](std::string_view b) { return bodyskel::parse_gltf(b, "fuzz.gltf", ""); });
}
