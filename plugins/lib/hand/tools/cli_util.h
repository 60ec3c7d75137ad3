#pragma once

// Helpers shared by the ssg-cs, ssg-gii and ssg-select tools (no CLI11 here: it is
// included once per executable).

#include <Eigen/Core>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace ssg::hand::cli {

using Json = nlohmann::ordered_json;

/// Thrown for bad command-line input; main prints it and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses "a,b[,c...]" into exactly `count` numbers; `what` names the option.
inline std::vector<double> ParseList(const std::string& text, size_t count, const std::string& what,
                                     const std::string& form) {
  std::vector<double> out;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || errno == ERANGE) {
      throw UsageError(what + ": '" + item + "' is not a number; expected " + form);
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != count) {
    throw UsageError(what + ": got " + std::to_string(out.size()) + " value(s) in '" + text +
                     "'; expected " + form);
  }
  for (double v : out) {
    if (!std::isfinite(v))
      throw UsageError(what + ": '" + text + "' has a NaN or infinite value; expected " + form);
  }
  return out;
}

/// "W,L,H" as three numbers, NaN and inf let through so that the box check names them.
inline std::vector<double> ParseListAllowNonFinite(const std::string& text) {
  std::vector<double> out;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0') {
      throw UsageError("--box: '" + item + "' is not a number; expected W,L,H in m");
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != 3) {
    throw UsageError("--box: got " + std::to_string(out.size()) + " value(s) in '" + text +
                     "'; expected W,L,H in m");
  }
  return out;
}

inline Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

inline std::string Fmt(const Eigen::Vector3d& v, int precision = 4) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "[%.*f; %.*f; %.*f]", precision, v.x(), precision, v.y(),
                precision, v.z());
  return buf;
}

/// The body of main(): runs `run`, maps a UsageError to exit code 2 and any other
/// error to 1, each with "<command>: <message>" on stderr.
inline int RunMain(const char* command, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << command << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << command << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ssg::hand::cli
