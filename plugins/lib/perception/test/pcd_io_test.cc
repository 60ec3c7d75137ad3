#include "ssg/perception/pcd_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "ssg/perception/object_catalog.h"

namespace ssg::perception {
namespace {

std::string TempPath(const std::string& name) {
  return testing::TempDir() + "/pcd_" + std::to_string(getpid()) + "_" + name;
}

OrganizedCloud SmallCloud() {
  OrganizedCloud c;
  c.width = 3;
  c.height = 2;
  for (int i = 0; i < 6; ++i) {
    c.xyz_m.push_back(0.1f * i);
    c.xyz_m.push_back(-0.25f * i);
    c.xyz_m.push_back(1.0f + i);
  }
  c.xyz_m[3 * 4] = c.xyz_m[3 * 4 + 1] = c.xyz_m[3 * 4 + 2] =
      std::numeric_limits<float>::quiet_NaN();
  return c;
}

void ExpectSame(const OrganizedCloud& a, const OrganizedCloud& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.xyz_m.size(), b.xyz_m.size());
  for (size_t i = 0; i < a.xyz_m.size(); ++i) {
    if (std::isnan(a.xyz_m[i])) {
      EXPECT_TRUE(std::isnan(b.xyz_m[i])) << i;
    } else {
      EXPECT_FLOAT_EQ(a.xyz_m[i], b.xyz_m[i]) << i;
    }
  }
}

TEST(PcdIoTest, BinaryAndAsciiRoundTripKeepOrganizationAndNaN) {
  for (PcdEncoding e : {PcdEncoding::kBinary, PcdEncoding::kAscii}) {
    const std::string p = TempPath(e == PcdEncoding::kAscii ? "a.pcd" : "b.pcd");
    WritePcd(p, SmallCloud(), e);
    ExpectSame(SmallCloud(), ReadPcd(p));
  }
}

// Tests reading a PCL-style file with an extra rgb field and a double-precision x.
TEST(PcdIoTest, ReadsExtraFieldsAndOtherTypes) {
  const std::string p = TempPath("rgb.pcd");
  std::ofstream(p) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 8 4 4 4\nTYPE F F F U\n"
                      "COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n"
                      "DATA ascii\n1.5 2 3 4278190080\nnan nan nan 0\n";
  const OrganizedCloud c = ReadPcd(p);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FLOAT_EQ(c.xyz_m[0], 1.5f);
  EXPECT_FLOAT_EQ(c.xyz_m[2], 3.f);
  EXPECT_TRUE(std::isnan(c.xyz_m[3]));
}

void ExpectFormatError(const std::string& path, const std::string& part) {
  try {
    ReadPcd(path);
    FAIL() << "accepted " << path;
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(PcdIoTest, MissingTruncatedAndMalformedFilesAreClearErrors) {
  ExpectFormatError(TempPath("missing.pcd"), "cannot open");
  const std::string bin = TempPath("trunc.pcd");
  WritePcd(bin, SmallCloud(), PcdEncoding::kBinary);
  {
    std::ifstream in(bin, std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(bin, std::ios::binary) << all.substr(0, all.size() - 10);
  }
  ExpectFormatError(bin, "truncated");
  const std::string asc = TempPath("trunc_ascii.pcd");
  WritePcd(asc, SmallCloud(), PcdEncoding::kAscii);
  {
    std::ifstream in(asc);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(asc) << all.substr(0, all.size() - 20);
  }
  ExpectFormatError(asc, "truncated");
  const std::string junk = TempPath("junk.pcd");
  std::ofstream(junk) << "hello world\n";
  ExpectFormatError(junk, "unknown header line");
  const std::string noxyz = TempPath("noxyz.pcd");
  std::ofstream(noxyz)
      << "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  ExpectFormatError(noxyz, "x, y and z");
  const std::string bad = TempPath("bad.pcd");
  std::ofstream(bad)
      << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 two 3\n";
  ExpectFormatError(bad, "'two' is not a number");
  const std::string comp = TempPath("comp.pcd");
  std::ofstream(comp)
      << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA binary_compressed\n";
  ExpectFormatError(comp, "not supported");
  const std::string count = TempPath("count.pcd");
  std::ofstream(count)
      << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n";
  ExpectFormatError(count, "POINTS 3 != WIDTH * HEIGHT 4");
}

// Headers that promise more than the file holds are refused from the header and the
// file's size alone: nothing is allocated for the points they claim.
TEST(PcdIoTest, HeadersPromisingMoreThanTheFileHoldsAreRefusedBeforeAllocating) {
  const std::string header = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  const std::string huge = TempPath("huge.pcd");
  std::ofstream(huge) << header << "WIDTH 170000000\nHEIGHT 1\nPOINTS 170000000\nDATA binary\n"
                      << std::string(24, '\0');
  ExpectFormatError(huge,
                    "the header promises 170000000 points of 12 bytes, the file holds 24 bytes");
  const std::string huge_ascii = TempPath("huge_ascii.pcd");
  std::ofstream(huge_ascii) << header << "WIDTH 170000000\nPOINTS 170000000\nDATA ascii\n1 2 3\n";
  ExpectFormatError(huge_ascii, "the header promises 170000000 points of 3 values");
  // WIDTH * HEIGHT = 2^64 + 4: it wrapped to POINTS 4.
  const std::string wraps = TempPath("wraps.pcd");
  std::ofstream(wraps) << header << "WIDTH 4611686018427387905\nHEIGHT 4\nPOINTS 4\nDATA ascii\n"
                       << "1 2 3\n1 2 3\n1 2 3\n1 2 3\n";
  ExpectFormatError(wraps, "WIDTH 4611686018427387905 or HEIGHT 4 is larger than 4294967295");
  const std::string sides = TempPath("sides.pcd");
  std::ofstream(sides) << header << "WIDTH 4294967295\nHEIGHT 4294967295\nDATA binary\n";
  ExpectFormatError(sides, "WIDTH * HEIGHT = 18446744065119617025 points");
  const std::string counts = TempPath("counts.pcd");
  std::ofstream(counts) << "FIELDS x y z h\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 2000000000\n"
                        << "WIDTH 1\nPOINTS 1\nDATA binary\n";
  ExpectFormatError(counts, "field 'h': unsupported SIZE 4 / COUNT 2000000000");
}

}  // namespace
}  // namespace ssg::perception
