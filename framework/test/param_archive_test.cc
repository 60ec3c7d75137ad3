#include "ssg/framework/param_archive.h"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ssg/framework/component.h"

namespace ssg {
namespace {

struct Inner {
  double gain = 0.5;
  int32_t count = 3;
  template <typename A>
  void Describe(A* a) {
    a->Visit("gain", &gain, {"N/m", 0.0, 2.0, "a gain"});
    a->Visit("count", &count, {"", 1, 10, "a count"});
  }
};

struct Outer {
  double rate_hz = 100.0;
  bool enabled = true;
  std::string mode = "fast";
  std::vector<double> weights{1.0, 2.0};
  std::array<double, 2> pair{{0.1, 0.2}};
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  uint16_t port = 49152;
  Inner inner;
  Inner flat;
  template <typename A>
  void Describe(A* a) {
    a->Visit("rate_hz", &rate_hz, {"Hz", 1.0, 1000.0, "rate"});
    a->Visit("enabled", &enabled, {"switch"});
    a->Visit("mode", &mode, FieldInfo::OneOf({"fast", "slow"}, "speed"));
    a->Visit("weights", &weights, {"", 0.0, {}, "weights"});
    a->Visit("pair", &pair, {"m", -1.0, 1.0, "a pair"});
    a->Visit("axis", &axis, {"", -1.0, 1.0, "an axis"});
    a->Visit("port", &port, {"port number"});
    a->Visit("inner", &inner);
    a->Visit("", &flat);
  }
};

ParameterSet Declared(Outer* o, const std::string& prefix = "") {
  ParameterSet set;
  ParamArchive declare(ParamArchive::Mode::kDeclare, &set, prefix);
  o->Describe(&declare);
  return set;
}

TEST(ParamArchiveTest, DeclaresEveryFieldWithItsDefaultTypeUnitAndRange) {
  Outer o;
  const ParameterSet set = Declared(&o);
  const std::vector<std::string> expected = {"rate_hz", "enabled", "mode", "weights",
                                             "pair", "axis", "port", "inner_gain",
                                             "inner_count", "gain", "count"};
  EXPECT_EQ(set.names(), expected);  // declaration order, nested names prefixed
  EXPECT_EQ(set.spec("rate_hz").type, ParamType::kDouble);
  EXPECT_EQ(set.spec("rate_hz").unit, "Hz");
  EXPECT_EQ(*set.spec("rate_hz").max, 1000.0);
  EXPECT_DOUBLE_EQ(set.GetDouble("rate_hz"), 100.0);
  EXPECT_TRUE(set.GetBool("enabled"));
  EXPECT_EQ(set.spec("mode").choices, (std::vector<std::string>{"fast", "slow"}));
  EXPECT_FALSE(set.spec("weights").list_size.has_value());
  EXPECT_EQ(*set.spec("pair").list_size, 2u);
  EXPECT_EQ(*set.spec("axis").list_size, 3u);
  EXPECT_EQ(set.GetDoubleList("axis"), (std::vector<double>{0, 0, 1}));
  // An integer field's range never exceeds its type.
  EXPECT_EQ(set.spec("port").type, ParamType::kInt);
  EXPECT_EQ(*set.spec("port").min, 0.0);
  EXPECT_EQ(*set.spec("port").max, 65535.0);
  EXPECT_EQ(set.GetInt("inner_count"), 3);
  EXPECT_EQ(set.spec("inner_gain").description, "a gain");
}

TEST(ParamArchiveTest, PrefixIsJoinedWithUnderscore) {
  Outer o;
  const ParameterSet set = Declared(&o, "arm");
  EXPECT_TRUE(set.Has("arm_rate_hz"));
  EXPECT_TRUE(set.Has("arm_inner_gain"));
  EXPECT_TRUE(set.Has("arm_gain"));
  EXPECT_FALSE(set.Has("rate_hz"));
}

TEST(ParamArchiveTest, LoadCopiesTheSetValuesIntoTheFields) {
  Outer o;
  ParameterSet set = Declared(&o);
  set.Set("rate_hz", 250.0);
  set.Set("enabled", false);
  set.Set("mode", std::string("slow"));
  set.Set("weights", std::vector<double>{3, 4, 5});
  set.Set("pair", std::vector<double>{-0.5, 0.5});
  set.Set("axis", std::vector<double>{1, 0, 0});
  set.Set("port", int64_t{7400});
  set.Set("inner_gain", 1.5);
  set.Set("count", int64_t{9});
  Outer loaded;
  ParamArchive load(ParamArchive::Mode::kLoad, &set, "");
  loaded.Describe(&load);
  EXPECT_DOUBLE_EQ(loaded.rate_hz, 250.0);
  EXPECT_FALSE(loaded.enabled);
  EXPECT_EQ(loaded.mode, "slow");
  EXPECT_EQ(loaded.weights, (std::vector<double>{3, 4, 5}));
  EXPECT_EQ(loaded.pair[0], -0.5);
  EXPECT_EQ(loaded.axis, Eigen::Vector3d::UnitX());
  EXPECT_EQ(loaded.port, 7400);
  EXPECT_DOUBLE_EQ(loaded.inner.gain, 1.5);
  EXPECT_DOUBLE_EQ(loaded.flat.gain, 0.5);
  EXPECT_EQ(loaded.flat.count, 9);
  EXPECT_EQ(loaded.inner.count, 3);
}

TEST(ParamArchiveTest, RefusesOutOfRangeAndWrongSizeWithTheName) {
  Outer o;
  ParameterSet set = Declared(&o);
  try {
    set.Set("port", int64_t{70000});
    FAIL() << "70000 accepted for a uint16_t";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("port"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("65535"), std::string::npos) << e.what();
  }
  EXPECT_THROW(set.Set("axis", std::vector<double>{1, 0}), ParameterError);
  EXPECT_THROW(set.Set("mode", std::string("medium")), ParameterError);
}

struct Bad {
  double x = 5.0;
  template <typename A>
  void Describe(A* a) {
    a->Visit("x", &x, {"m", 0.0, 1.0, "out of its range"});
  }
};

TEST(ParamArchiveTest, ADefaultOutsideItsOwnRangeIsABugCaughtAtDeclaration) {
  Bad bad;
  ParameterSet set;
  ParamArchive declare(ParamArchive::Mode::kDeclare, &set, "");
  EXPECT_THROW(bad.Describe(&declare), ParameterError);
}

class BoundComponent final : public Component {
 public:
  BoundComponent() { DeclareParams("", &p_); }
  void OnConfigure() override { seen_rate_hz = p_.rate_hz; }
  double seen_rate_hz = 0;

 private:
  Outer p_;
};

TEST(ParamArchiveTest, ComponentConfigureFillsTheBoundStructBeforeOnConfigure) {
  BoundComponent c;
  c.mutable_parameters().Set("rate_hz", 42.0);
  c.Configure();
  EXPECT_DOUBLE_EQ(c.seen_rate_hz, 42.0);
}

}  // namespace
}  // namespace ssg
