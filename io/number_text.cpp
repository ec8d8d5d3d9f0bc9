#include "io/number_text.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace bodyskel {

void append_number(std::string& out, float x) {
  if (x == 0.0f) x = 0.0f;  // no "-0"
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, static_cast<size_t>(r.ptr - buf));
}

void append_coordinate(std::string& out, double origin, float local) {
  if (origin == 0.0) return append_number(out, local);
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, origin + static_cast<double>(local));
  out.append(buf, static_cast<size_t>(r.ptr - buf));
}

void append_index(std::string& out, uint64_t x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, static_cast<size_t>(r.ptr - buf));
}

void append_rounded(std::string& out, double x, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double r = std::round(x * scale) / scale;
  if (r == 0.0) r = 0.0;
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, r, std::chars_format::fixed, decimals);
  const char* end = res.ptr;
  if (decimals > 0) {
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
  }
  out.append(buf, static_cast<size_t>(end - buf));
}

}  // namespace bodyskel
