// What every fuzz target does with a parsed mesh: run the same cleanup load_mesh runs,
// so the weld and the degenerate tests see hostile geometry too. InputError is the
// expected answer to bad bytes; anything else escaping is a finding.
#pragma once

#include "core/error.h"
#include "core/mesh.h"
#include "io/mesh_cleanup.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace bodyskel::fuzz {

template <typename Parse>
int run(const uint8_t* data, size_t size, Parse parse) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    Mesh m = parse(bytes);
    weld_and_clean(m, LoadOptions{});
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace bodyskel::fuzz
