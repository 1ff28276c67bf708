// Errors of the projection library.
//
// Two kinds, by layer (see docs/conventions.md):
//  - SetupError: a physical set-up that cannot work (eye behind the window, a
//    projector that looks away, ...). It names the logical field of the set-up
//    that is at fault, in site-file spelling ("viewer.eye"), so that the site
//    loader can turn it into an InputError pointing at the file and line.
//  - InputError: bad input from a file. what() is one line:
//      "<file>:<line>: <field>: <reason>"   (":<line>" left out when unknown),
//    with every part made printable (projection::printable: no control characters,
//    no NUL, long parts shortened), so that hostile input cannot reach the terminal.
#pragma once

#include <stdexcept>
#include <string>

#include <projection/input.h>

namespace projection {

class SetupError : public std::runtime_error {
public:
  SetupError(std::string field, const std::string& reason)
      : std::runtime_error(field + ": " + reason), field_(std::move(field)), reason_(reason) {}
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

private:
  std::string field_;
  std::string reason_;
};

class InputError : public std::runtime_error {
public:
  InputError(std::string file, int line, std::string field, const std::string& reason)
      : std::runtime_error(format(file, line, field, reason)), file_(std::move(file)), line_(line),
        field_(std::move(field)), reason_(reason) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; } // 0 when unknown
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

private:
  static std::string format(const std::string& file, int line, const std::string& field,
                            const std::string& reason) {
    std::string s = printable(file, 256);
    if (line > 0)
      s.append(":").append(std::to_string(line));
    s.append(": ");
    if (!field.empty())
      s.append(printable(field, 128)).append(": ");
    return s.append(printable(reason, 640));
  }
  std::string file_;
  int line_;
  std::string field_;
  std::string reason_;
};

} // namespace projection
