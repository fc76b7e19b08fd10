#pragma once
// Typed errors thrown by the libraries: Error and its kinds for bad input, InvariantError for a bug.
// Libraries never print or exit; the CLI turns these into one-line messages and exit codes (bad usage -> 2,
// bad input -> 1).
#include <stdexcept>
#include <string>

namespace basin {

/// Base of every exception the libraries throw on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file could not be read, parsed or written. `path()` names it; `what()` is "PATH: problem".
class IoError : public Error {
 public:
  enum class Kind {
    kNotFound,
    kUnreadable,
    kUnknownFormat,
    kParse,
    kEmpty,
    kBadCoordinates,
    kBadIndex,
    kWrite
  };
  IoError(Kind kind, std::string path, const std::string& problem)
      : Error(path + ": " + problem), kind_(kind), path_(std::move(path)) {}
  Kind kind() const { return kind_; }
  const std::string& path() const { return path_; }

 private:
  Kind kind_;
  std::string path_;
};

/// The input mesh is unusable for the requested operation (empty, NaN coordinates, bad indices, ...).
class MeshError : public Error {
 public:
  using Error::Error;
};

/// An option is out of its documented range.
class OptionError : public Error {
 public:
  using Error::Error;
};

/// A broken internal invariant: a bug in basin, never an answer about the input. Deliberately not an Error,
/// so that code treating every Error as an expected answer (a pipeline skipping bad files, the fuzz targets)
/// does not swallow it: the fuzzers report it as a finding, the CLI as an internal error, the C API as
/// BASIN_ERROR_INTERNAL.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// The caller asked to stop through a progress callback.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace basin
