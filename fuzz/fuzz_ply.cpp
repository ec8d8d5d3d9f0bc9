// libFuzzer target: the PLY fast reader (ASCII and binary).
#include "fuzz_common.h"
#include "io/ply_fast_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return bodyskel::fuzz::run(data, size, [](std::string_view b) { return bodyskel::parse_ply(b, "fuzz.ply"); });
}
