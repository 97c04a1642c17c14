#pragma once
// Typed exceptions of the library. The command line catches tessera::core::Error and prints
// what() alone, so every message must name the offending file and line or frame by itself.
#include <stdexcept>
#include <string>

namespace tessera::core {

/// Base of every error Tessera throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad user input: a file that is missing, truncated, malformed or inconsistent.
class InputError : public Error {
 public:
  /// `where` is "path" or "path:line" or "path: frame N"; the message reads "where: what".
  InputError(const std::string& where, const std::string& what)
      : Error(where.empty() ? what : where + ": " + what), where_(where) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

/// An invalid parameter or argument (out of range, inconsistent options).
class ParameterError : public Error {
 public:
  using Error::Error;
};

/// Input is well-formed but the computation cannot proceed (too few pairs, degenerate data).
class ComputeError : public Error {
 public:
  using Error::Error;
};

}  // namespace tessera::core
