# Test plugins, each folder one situation the loader must handle; tests point
# --plugins (or the loader) at ${IPEM_TEST_PLUGIN_ROOT}/<folder>. None goes
# to the build's own plugin folder, so `ipem plugins` never lists them.
set(IPEM_TEST_PLUGIN_ROOT "${CMAKE_CURRENT_BINARY_DIR}" PARENT_SCOPE)
set(root "${CMAKE_CURRENT_BINARY_DIR}")

ipem_add_plugin(test_good
  SOURCES good_plugin.cc count_unexecuted.cc fewest_fixes.cc
  OUTPUT_DIRECTORY "${root}/good")
ipem_add_plugin(test_throwing SOURCES throwing_plugin.cc OUTPUT_DIRECTORY "${root}/throwing")
ipem_add_plugin(test_size_limit SOURCES size_limit_plugin.cc OUTPUT_DIRECTORY "${root}/size_limit")
ipem_add_plugin(test_clash
  SOURCES clash_plugin.cc count_unexecuted.cc
  OUTPUT_DIRECTORY "${root}/clash")
ipem_add_plugin(duplicate_first SOURCES duplicate_first.cc OUTPUT_DIRECTORY "${root}/duplicate_a")
ipem_add_plugin(duplicate_second SOURCES duplicate_second.cc OUTPUT_DIRECTORY "${root}/duplicate_b")
ipem_add_plugin(registers_nothing SOURCES bad/registers_nothing.cc OUTPUT_DIRECTORY "${root}/bad")
ipem_add_plugin(register_throws SOURCES bad/register_throws.cc OUTPUT_DIRECTORY "${root}/bad")

# Broken on purpose, so built by hand rather than by ipem_add_plugin.
foreach(bad wrong_version no_entry null_name null_register)
  add_library(ipem_test_${bad} MODULE bad/${bad}.cc)
  target_link_libraries(ipem_test_${bad} PRIVATE ipem_plugin_api)
  set_target_properties(ipem_test_${bad} PROPERTIES
    PREFIX "" OUTPUT_NAME ${bad} SUFFIX "${CMAKE_SHARED_MODULE_SUFFIX}"
    LIBRARY_OUTPUT_DIRECTORY "$<1:${root}/bad>"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endforeach()
configure_file(bad/not-a-plugin.so "${root}/bad/not-a-plugin.so" COPYONLY)

set(IPEM_TEST_PLUGIN_TARGETS
  ipem_plugin_test_good ipem_plugin_test_throwing ipem_plugin_test_clash
  ipem_plugin_duplicate_first ipem_plugin_duplicate_second
  ipem_plugin_registers_nothing ipem_plugin_register_throws
  ipem_test_wrong_version ipem_test_no_entry ipem_test_null_name ipem_test_null_register
  PARENT_SCOPE)
