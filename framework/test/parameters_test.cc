#include "ssg/framework/parameters.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ssg {
namespace {

ParamSpec Rate() {
  ParamSpec s;
  s.name = "rate_hz";
  s.type = ParamType::kDouble;
  s.default_value = 100.0;
  s.min = 0.1;
  s.max = 1000.0;
  s.unit = "Hz";
  return s;
}

std::string ErrorOf(ParameterSet& p, const std::string& name, ParamValue v) {
  try {
    p.Set(name, std::move(v));
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(ParametersTest, DefaultIsReadBack) {
  ParameterSet p;
  p.Declare(Rate());
  EXPECT_DOUBLE_EQ(p.GetDouble("rate_hz"), 100.0);
}

TEST(ParametersTest, OutOfRangeNamesParameterValueAndRange) {
  ParameterSet p;
  p.Declare(Rate());
  std::string e = ErrorOf(p, "rate_hz", 5000.0);
  EXPECT_NE(e.find("rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("5000"), std::string::npos) << e;
  EXPECT_NE(e.find("[0.1, 1000]"), std::string::npos) << e;
  EXPECT_NE(e.find("Hz"), std::string::npos) << e;
  EXPECT_DOUBLE_EQ(p.GetDouble("rate_hz"), 100.0) << "a refused value must not be kept";
}

TEST(ParametersTest, NanIsRefused) {
  ParameterSet p;
  p.Declare(Rate());
  EXPECT_NE(ErrorOf(p, "rate_hz", std::nan("")).find("not a finite number"), std::string::npos);
}

TEST(ParametersTest, WrongTypeSaysWhatIsExpected) {
  ParameterSet p;
  p.Declare(Rate());
  std::string e = ErrorOf(p, "rate_hz", std::string("fast"));
  EXPECT_NE(e.find("expected a double"), std::string::npos) << e;
  EXPECT_NE(e.find("got a string"), std::string::npos) << e;
}

TEST(ParametersTest, IntIsAcceptedForDouble) {
  ParameterSet p;
  p.Declare(Rate());
  p.Set("rate_hz", int64_t{30});
  EXPECT_DOUBLE_EQ(p.GetDouble("rate_hz"), 30.0);
}

TEST(ParametersTest, StringChoicesAreEnforced) {
  ParameterSet p;
  ParamSpec s;
  s.name = "mode";
  s.type = ParamType::kString;
  s.default_value = std::string("wall");
  s.choices = {"wall", "sim"};
  p.Declare(s);
  p.Set("mode", std::string("sim"));
  EXPECT_EQ(p.GetString("mode"), "sim");
  std::string e = ErrorOf(p, "mode", std::string("real"));
  EXPECT_NE(e.find("{wall, sim}"), std::string::npos) << e;
}

TEST(ParametersTest, ListSizeAndElementRangeAreChecked) {
  ParameterSet p;
  ParamSpec s;
  s.name = "xyz_m";
  s.type = ParamType::kDoubleList;
  s.default_value = std::vector<double>{0, 0, 0};
  s.list_size = 3;
  s.min = -2.0;
  s.max = 2.0;
  s.unit = "m";
  p.Declare(s);
  EXPECT_NE(ErrorOf(p, "xyz_m", std::vector<double>{1, 2}).find("has 2 elements"), std::string::npos);
  EXPECT_NE(ErrorOf(p, "xyz_m", std::vector<double>{1, 3, 0}).find("element 1"), std::string::npos);
  p.Set("xyz_m", std::vector<double>{0.5, -1.5, 2.0});
  EXPECT_DOUBLE_EQ(p.GetDoubleList("xyz_m")[1], -1.5);
}

TEST(ParametersTest, DuplicateAndInvalidNamesAreRefused) {
  ParameterSet p;
  p.Declare(Rate());
  EXPECT_THROW(p.Declare(Rate()), ParameterError);
  ParamSpec bad = Rate();
  bad.name = "Rate-Hz";
  EXPECT_THROW(p.Declare(bad), ParameterError);
}

TEST(ParametersTest, DefaultOutsideItsOwnRangeIsRefused) {
  ParameterSet p;
  ParamSpec s = Rate();
  s.default_value = 0.0;
  EXPECT_THROW(p.Declare(s), ParameterError);
}

TEST(ParametersTest, UnknownNameIsAnError) {
  ParameterSet p;
  EXPECT_THROW(p.GetDouble("nope"), ParameterError);
  EXPECT_THROW(p.Set("nope", 1.0), ParameterError);
}

TEST(ParametersTest, AllowedTextDescribesTheSpec) {
  EXPECT_EQ(Rate().AllowedText(), "a double in [0.1, 1000] Hz");
}

}  // namespace
}  // namespace ssg
