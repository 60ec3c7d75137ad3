#include "ssg/perception/pcd_io.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "ssg/perception/object_catalog.h"

namespace ssg::perception {
namespace {

struct Field {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  size_t offset = 0;  // bytes into a binary point record
};

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw FormatError(path + ": " + what);
}

// Reads one field of type T; memcpy because binary records need not be aligned.
template <typename T>
double Read(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

double ReadValue(const char* p, const Field& f) {
  switch (f.type) {
    case 'F':
      return f.size == 4 ? Read<float>(p) : Read<double>(p);
    case 'I':
      if (f.size == 1) return Read<int8_t>(p);
      if (f.size == 2) return Read<int16_t>(p);
      if (f.size == 4) return Read<int32_t>(p);
      return Read<int64_t>(p);
    default:
      if (f.size == 1) return Read<uint8_t>(p);
      if (f.size == 2) return Read<uint16_t>(p);
      if (f.size == 4) return Read<uint32_t>(p);
      return Read<uint64_t>(p);
  }
}

}  // namespace

OrganizedCloud ReadPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open file (does it exist and is it readable?)");
  std::vector<Field> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  long long width = -1, height = -1, points = -1;
  std::string data;
  std::string line;
  int line_no = 0;
  while (data.empty() && std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string key;
    s >> key;
    auto where = [&] { return "header line " + std::to_string(line_no) + " (" + key + ")"; };
    if (key == "VERSION") continue;
    if (key == "FIELDS") {
      std::string name;
      while (s >> name) fields.push_back(Field{name});
    } else if (key == "SIZE") {
      int v;
      while (s >> v) sizes.push_back(v);
    } else if (key == "TYPE") {
      std::string t;
      while (s >> t) types.push_back(t.empty() ? '?' : t[0]);
    } else if (key == "COUNT") {
      int v;
      while (s >> v) counts.push_back(v);
    } else if (key == "WIDTH") {
      if (!(s >> width) || width < 0) Fail(path, where() + ": not a non-negative integer");
    } else if (key == "HEIGHT") {
      if (!(s >> height) || height < 0) Fail(path, where() + ": not a non-negative integer");
    } else if (key == "POINTS") {
      if (!(s >> points) || points < 0) Fail(path, where() + ": not a non-negative integer");
    } else if (key == "VIEWPOINT") {
      continue;
    } else if (key == "DATA") {
      s >> data;
      if (data.empty()) Fail(path, where() + ": missing encoding");
    } else {
      Fail(path, "unknown header line " + std::to_string(line_no) + ": '" + line +
                     "' (is this a PCD file?)");
    }
  }
  if (data.empty()) Fail(path, "no DATA line: not a PCD file or truncated header");
  if (fields.empty()) Fail(path, "no FIELDS in the header");
  if (sizes.size() != fields.size() || types.size() != fields.size()) {
    Fail(path, "FIELDS, SIZE and TYPE have different lengths");
  }
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) Fail(path, "FIELDS and COUNT have different lengths");
  if (width < 0) Fail(path, "no WIDTH in the header");
  if (height < 0) height = 1;
  if (points < 0) points = width * height;
  if (points != width * height) {
    Fail(path, "POINTS " + std::to_string(points) + " != WIDTH * HEIGHT " +
                   std::to_string(width * height));
  }
  size_t record = 0;
  int ix = -1, iy = -1, iz = -1;
  for (size_t k = 0; k < fields.size(); ++k) {
    Field& f = fields[k];
    f.size = sizes[k];
    f.type = types[k];
    f.count = counts[k];
    if (f.type != 'F' && f.type != 'I' && f.type != 'U') {
      Fail(path, "field '" + f.name + "': TYPE must be F, I or U");
    }
    if (!(f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8) ||
        (f.type == 'F' && f.size != 4 && f.size != 8) || f.count < 1) {
      Fail(path, "field '" + f.name + "': unsupported SIZE/COUNT");
    }
    f.offset = record;
    record += static_cast<size_t>(f.size) * f.count;
    if (f.name == "x") ix = static_cast<int>(k);
    if (f.name == "y") iy = static_cast<int>(k);
    if (f.name == "z") iz = static_cast<int>(k);
  }
  if (ix < 0 || iy < 0 || iz < 0) Fail(path, "the FIELDS must include x, y and z");
  OrganizedCloud cloud;
  cloud.width = static_cast<uint32_t>(width);
  cloud.height = static_cast<uint32_t>(height);
  const size_t n = static_cast<size_t>(points);
  cloud.xyz_m.resize(3 * n);
  const int xyz[3] = {ix, iy, iz};
  if (data == "ascii") {
    std::string token;
    for (size_t i = 0; i < n; ++i) {
      // A point is one line, but readers in the wild tolerate any whitespace.
      for (size_t k = 0; k < fields.size(); ++k) {
        for (int c = 0; c < fields[k].count; ++c) {
          if (!(in >> token)) {
            Fail(path, "truncated: " + std::to_string(i) + " of " + std::to_string(n) +
                           " points in the ASCII data");
          }
          for (int a = 0; a < 3; ++a) {
            if (static_cast<int>(k) != xyz[a] || c != 0) continue;
            if (token == "nan" || token == "NaN" || token == "-nan") {
              cloud.xyz_m[3 * i + a] = std::numeric_limits<float>::quiet_NaN();
            } else {
              char* end = nullptr;
              const float v = std::strtof(token.c_str(), &end);
              if (end == token.c_str() || *end != '\0') {
                Fail(path, "point " + std::to_string(i) + ": '" + token + "' is not a number");
              }
              cloud.xyz_m[3 * i + a] = v;
            }
          }
        }
      }
    }
  } else if (data == "binary") {
    std::vector<char> buf(record * n);
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (static_cast<size_t>(in.gcount()) != buf.size()) {
      Fail(path, "truncated: " + std::to_string(in.gcount()) + " of " + std::to_string(buf.size()) +
                     " bytes of binary data");
    }
    for (size_t i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) {
        const Field& f = fields[xyz[a]];
        cloud.xyz_m[3 * i + a] = static_cast<float>(ReadValue(&buf[i * record + f.offset], f));
      }
    }
  } else if (data == "binary_compressed") {
    Fail(path,
         "DATA binary_compressed is not supported; convert with "
         "'pcl_convert_pcd_ascii_binary FILE OUT 1'");
  } else {
    Fail(path, "unknown DATA encoding '" + data + "' (ascii or binary)");
  }
  return cloud;
}

void WritePcd(const std::string& path, const OrganizedCloud& cloud, PcdEncoding encoding) {
  if (cloud.xyz_m.size() != 3 * cloud.size()) {
    throw std::invalid_argument("WritePcd: cloud has " + std::to_string(cloud.xyz_m.size()) +
                                " floats, expected 3 * width * height");
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\n"
      << "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << cloud.width << "\nHEIGHT " << cloud.height
      << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << cloud.size() << "\nDATA "
      << (encoding == PcdEncoding::kAscii ? "ascii" : "binary") << "\n";
  if (encoding == PcdEncoding::kBinary) {
    out.write(reinterpret_cast<const char*>(cloud.xyz_m.data()),
              static_cast<std::streamsize>(cloud.xyz_m.size() * sizeof(float)));
  } else {
    char buf[96];
    for (size_t i = 0; i < cloud.size(); ++i) {
      const float* p = &cloud.xyz_m[3 * i];
      if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) {
        out << "nan nan nan\n";
      } else {
        std::snprintf(buf, sizeof(buf), "%.9g %.9g %.9g\n", p[0], p[1], p[2]);
        out << buf;
      }
    }
  }
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

}  // namespace ssg::perception
