ssg_add_plugin(selector_closure_signature
  SOURCES closure_signature_selector.cc ../common/selector_component.cc
  LIBRARIES ssg::hand ssg::msgs)

if(SSG_BUILD_TESTS)
  add_executable(selector_closure_signature_test test/closure_signature_selector_test.cc)
  target_link_libraries(selector_closure_signature_test PRIVATE
    ssg::framework ssg::msgs ssg::test_support GTest::gtest_main)
  target_compile_definitions(selector_closure_signature_test PRIVATE
    SSG_SELECTOR_PLUGIN="$<TARGET_FILE:ssg_plugin_selector_closure_signature>")
  add_dependencies(selector_closure_signature_test ssg_plugin_selector_closure_signature)
  gtest_discover_tests(selector_closure_signature_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
endif()
