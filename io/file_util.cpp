#include "io/file_util.h"

#include "core/error.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace bodyskel {

namespace fs = std::filesystem;

uint64_t checked_file_size(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, "no such file");
  if (fs::is_directory(st)) throw InputError(path, "is a directory, not a mesh file");
  if (!fs::is_regular_file(st)) throw InputError(path, "not a regular file");
  const uint64_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "cannot read file size: " + ec.message());
  if (size == 0) throw InputError(path, "file is empty");
  return size;
}

std::string read_file(const std::string& path) {
  const uint64_t size = checked_file_size(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in.gcount()) != size) throw InputError(path, "read failed before end of file");
  return bytes;
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(path, std::string("cannot create ") + tmp + ": " + std::strerror(errno));
    try {
      write(out);
    } catch (...) {
      out.close();
      fs::remove(tmp, ec);
      throw;
    }
    out.close();  // flushes; a full disk shows up here
    if (out.fail()) {
      fs::remove(tmp, ec);
      throw OutputError(path, "write failed (disk full?)");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw OutputError(path, "cannot rename " + tmp + " onto it: " + ec.message());
  }
}

}  // namespace bodyskel
