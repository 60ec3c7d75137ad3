// The task component without transport (ssg::test_support::ComponentHarness), built
// from its sources so that the test can look at the task's state: how it reads
// joint_states.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scoop_grasp_component.h"
#include "ssg/framework/dds.h"
#include "ssg/test_support/component_harness.h"

namespace ssg::task {
namespace {

using ::ssg::test_support::ComponentHarness;

const std::vector<std::string> kJoints = {"iiwa_joint_1", "iiwa_joint_2", "iiwa_joint_3",
                                          "iiwa_joint_4", "iiwa_joint_5", "iiwa_joint_6",
                                          "iiwa_joint_7"};

struct JointStateMsg {
  std::vector<std::string> names;
  std::vector<double> position;
  std::vector<char*> name_ptrs;
  ssg_msgs_JointState msg{};
  JointStateMsg(std::vector<std::string> n, std::vector<double> q)
      : names(std::move(n)), position(std::move(q)) {
    for (auto& s : names) name_ptrs.push_back(s.data());
    dds::Borrow(msg.name, name_ptrs);
    dds::Borrow(msg.position_rad, position);
  }
};

class TaskJointStatesTest : public ::testing::Test {
 protected:
  TaskJointStatesTest() : h_(std::make_unique<ScoopGraspComponent>(), "task") { h_.Start(); }
  const ScoopGraspTask& task() {
    return *static_cast<const ScoopGraspComponent&>(h_.component()).task();
  }
  ComponentHarness h_;
};

TEST_F(TaskJointStatesTest, NamedJointsAreReadByNameInAnyOrder) {
  // Joint k at 0.1 k rad, sent in the order 3, 6, 0, 5, 1, 4, 2.
  const std::vector<int> order = {3, 6, 0, 5, 1, 4, 2};
  std::vector<std::string> names;
  std::vector<double> q;
  for (int k : order) {
    names.push_back(kJoints[k]);
    q.push_back(0.1 * k);
  }
  JointStateMsg m(names, q);
  h_.Feed("joint_states", m.msg);
  ASSERT_TRUE(task().measured_q().has_value());
  for (int k = 0; k < 7; ++k) EXPECT_DOUBLE_EQ((*task().measured_q())[k], 0.1 * k) << kJoints[k];
}

TEST_F(TaskJointStatesTest, UnnamedJointsAreInTheModelsOrder) {
  JointStateMsg m({}, {0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1});
  h_.Feed("joint_states", m.msg);
  ASSERT_TRUE(task().measured_q().has_value());
  EXPECT_DOUBLE_EQ((*task().measured_q())[0], 0.7);
  EXPECT_DOUBLE_EQ((*task().measured_q())[6], 0.1);
}

TEST_F(TaskJointStatesTest, AWrongCountAnUnknownNameAndANaNAreIgnored) {
  JointStateMsg good({}, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7});
  h_.Feed("joint_states", good.msg);
  JointStateMsg six({}, {1, 1, 1, 1, 1, 1});
  h_.Feed("joint_states", six.msg);
  std::vector<std::string> names = kJoints;
  names[4] = "elbow";
  JointStateMsg unknown(names, {1, 1, 1, 1, 1, 1, 1});
  h_.Feed("joint_states", unknown.msg);
  JointStateMsg nan({}, {1, 1, std::nan(""), 1, 1, 1, 1});
  h_.Feed("joint_states", nan.msg);
  ASSERT_TRUE(task().measured_q().has_value());
  EXPECT_DOUBLE_EQ((*task().measured_q())[0], 0.1) << "a refused joint state was used";
  EXPECT_DOUBLE_EQ((*task().measured_q())[2], 0.3);
}

}  // namespace
}  // namespace ssg::task
