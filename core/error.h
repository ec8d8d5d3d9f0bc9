// Typed errors. Every message names what failed and, where it can, what to try.
#pragma once

#include <stdexcept>
#include <string>

namespace bodyskel {

// Base of every error the engine throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The input file cannot be read as a mesh: missing, unknown format, truncated,
// malformed, out-of-range indices, non-finite coordinates, no usable triangles.
class InputError : public Error {
 public:
  InputError(const std::string& path, const std::string& problem, const std::string& hint = {})
      : Error(path + ": " + problem + (hint.empty() ? "" : " (" + hint + ")")), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The mesh was read but is not a standing humanoid the method can handle; names the
// stage that found out and why.
class NotHumanoidError : public Error {
 public:
  NotHumanoidError(const std::string& stage, const std::string& reason)
      : Error("not a standing humanoid: " + stage + ": " + reason), stage_(stage) {}
  const std::string& stage() const { return stage_; }

 private:
  std::string stage_;
};

// An OpenCL platform, device, build or launch failed.
class BackendError : public Error {
 public:
  using Error::Error;
};

// A result could not be written (disk full, permissions, ...).
class OutputError : public Error {
 public:
  OutputError(const std::string& path, const std::string& problem)
      : Error(path + ": " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace bodyskel
