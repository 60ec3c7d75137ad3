# Cross-cutting tests: messages, the CLI, deployments across processes.
add_executable(msgs_json_test msgs_json_test.cc)
target_link_libraries(msgs_json_test PRIVATE ssg::msgs GTest::gtest_main nlohmann_json::nlohmann_json)
gtest_discover_tests(msgs_json_test DISCOVERY_TIMEOUT 30)
