// libFuzzer target: the OBJ fast reader.
#include "fuzz_common.h"
#include "io/obj_fast_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return bodyskel::fuzz::run(data, size, [](std::string_view b) { return bodyskel::parse_obj(b, "fuzz.obj"); });
}
