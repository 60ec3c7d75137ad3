#include "ssg/test_support/component_harness.h"

#include <gtest/gtest.h>

#include <vector>

#include "ssg/core.h"

namespace ssg::test_support {
namespace {

// The sequence source publishes `count` samples at `rate_hz` on its periodic, then asks
// the process to stop: the harness runs its periodic on the test's clock and collects
// every sample, with the header the framework stamps.
TEST(ComponentHarnessTest, RunsPeriodicsOnTheTestClockAndCollectsOutputs) {
  ComponentHarness h(SSG_SOURCE_PLUGIN, "ssg.util.sequence_source");
  h.parameters().Set("count", int64_t{5});
  h.parameters().Set("rate_hz", 100.0);
  h.parameters().Set("payload_bytes", int64_t{3});
  std::vector<int64_t> stamps;
  std::vector<uint32_t> seqs;
  std::vector<std::vector<uint8_t>> payloads;
  h.OnOutput<ssg_core_Blob>("out", [&](const ssg_core_Blob& m) {
    stamps.push_back(m.header.stamp_ns);
    seqs.push_back(m.header.seq);
    payloads.emplace_back(m.data._buffer, m.data._buffer + m.data._length);
  });
  h.Start(1'000'000);
  h.AdvanceTo(35'000'000);  // ticks at 11, 21, 31 ms
  ASSERT_EQ(stamps.size(), 3u);
  EXPECT_EQ(stamps, (std::vector<int64_t>{11'000'000, 21'000'000, 31'000'000}));
  EXPECT_EQ(seqs, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(payloads[2], (std::vector<uint8_t>{2, 3, 4}));
  EXPECT_EQ(h.NowNs(), 35'000'000);
  EXPECT_FALSE(h.shutdown_requested());
  h.AdvanceBy(1.0);
  EXPECT_EQ(h.published("out"), 5u);
  EXPECT_TRUE(h.shutdown_requested());
  EXPECT_EQ(h.exit_code(), 0);
  EXPECT_EQ(h.shutdown_reason(), "published all samples");
}

TEST(ComponentHarnessTest, FeedsInputsSynchronously) {
  ComponentHarness h(SSG_RELAY_PLUGIN, "ssg.util.relay");
  std::vector<uint32_t> relayed;
  h.OnOutput<ssg_core_Blob>("out", [&](const ssg_core_Blob& m) { relayed.push_back(m.header.seq); });
  h.Start();
  ssg_core_Blob in{};
  in.header.seq = 41;
  h.Feed("in", in);
  in.header.seq = 42;
  h.Feed("in", in);
  EXPECT_EQ(relayed, (std::vector<uint32_t>{41, 42}));
}

TEST(ComponentHarnessTest, WrongPortNamesAndTypesAreRefused) {
  ComponentHarness h(SSG_RELAY_PLUGIN, "ssg.util.relay");
  try {
    h.Feed("input", ssg_core_Blob{});
    FAIL() << "an unknown input was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ComponentHarness: no input named 'input'; the component's: in");
  }
  EXPECT_THROW(h.Feed("in", ssg_core_Clock{}), std::invalid_argument);
  EXPECT_THROW(h.OnOutput<ssg_core_Clock>("out", [](const ssg_core_Clock&) {}),
               std::invalid_argument);
  EXPECT_THROW(h.AdvanceBy(1.0), std::logic_error);
}

}  // namespace
}  // namespace ssg::test_support
