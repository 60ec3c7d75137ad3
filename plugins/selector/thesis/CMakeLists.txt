ssg_add_plugin(selector_thesis
  SOURCES thesis_selector.cc ../common/selector_component.cc
  LIBRARIES ssg::hand ssg::msgs)

if(SSG_BUILD_TESTS)
  add_executable(selector_thesis_test test/thesis_selector_test.cc)
  target_link_libraries(selector_thesis_test PRIVATE ssg::framework ssg::msgs ssg::test_support GTest::gtest_main)
  target_compile_definitions(selector_thesis_test PRIVATE
    SSG_SELECTOR_PLUGIN="$<TARGET_FILE:ssg_plugin_selector_thesis>")
  add_dependencies(selector_thesis_test ssg_plugin_selector_thesis)
  gtest_discover_tests(selector_thesis_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
endif()
