# Examples built with the project (the out-of-tree plugin templates in
# templates/ are built by the SDK test instead, against an installed ipem).
add_subdirectory(effectors)

# The worked example of docs/writing-a-plugin.md, also built in the tree for
# its tests (tests/apps/examples_test.cc); its own CMakeLists.txt builds it out
# of tree against the installed SDK (tests/sdk). Written to a folder of its
# own, so `ipem` loads it only when asked (--plugins).
set(IPEM_EXAMPLE_PLUGIN_DIR "${PROJECT_BINARY_DIR}/examples/plugins" PARENT_SCOPE)
ipem_add_plugin(bind_variable
  SOURCES plugins/bind-variable/bind_variable_plugin.cc plugins/bind-variable/bind_variable.cc
  OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples/plugins")
