# Examples built with the project. The out-of-tree plugin templates in
# templates/ are built by the SDK test against an installed ipem; the
# strategy template is also built here, below.
add_subdirectory(effectors)

# The worked example of docs/writing-a-plugin.md, also built in the tree for
# its tests (tests/apps/examples_test.cc); its own CMakeLists.txt builds it out
# of tree against the installed SDK (tests/sdk). Written to a folder of its
# own, so `ipem` loads it only when asked (--plugins).
set(IPEM_EXAMPLE_PLUGIN_DIR "${PROJECT_BINARY_DIR}/examples/plugins" PARENT_SCOPE)
ipem_add_plugin(bind_variable
  SOURCES plugins/bind-variable/bind_variable_plugin.cc plugins/bind-variable/bind_variable.cc
  OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples/plugins")

# The strategy template, also built in the tree so that the planning
# benchmark can compare it with the shipped strategies (docs/strategies.md:
# --plan-arg=--plugins=build/release/examples/plugins/fewest_fixes_first.so).
# Its own CMakeLists.txt is the out-of-tree project the SDK test builds.
ipem_add_plugin(fewest_fixes_first
  SOURCES templates/strategy/fewest_fixes_first_plugin.cc templates/strategy/fewest_fixes_first.cc
  OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples/plugins")
