// libFuzzer target: the Collada reader (pugixml parse + scene walk).
#include "fuzz_common.h"
#include "io/collada_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return bodyskel::fuzz::run(data, size, [](std::string_view b) { return bodyskel::parse_collada(b, "fuzz.dae"); });
}
