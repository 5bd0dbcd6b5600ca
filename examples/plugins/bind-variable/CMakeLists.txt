# bind-variable, the worked example of docs/writing-a-plugin.md: a knowledge
# source plugin built out of tree against an installed ipem SDK.
cmake_minimum_required(VERSION 3.25)
project(ipem_bind_variable VERSION 1.0 LANGUAGES CXX)

find_package(ipem 0.1 REQUIRED)  # -DCMAKE_PREFIX_PATH=<ipem prefix>

# The module bind_variable.so (installed to lib/ipem/plugins under
# CMAKE_INSTALL_PREFIX) and the static library ipem_plugin_bind_variable_static.
ipem_add_plugin(bind_variable SOURCES bind_variable_plugin.cc bind_variable.cc)
foreach(target ipem_plugin_bind_variable ipem_plugin_bind_variable_static)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endforeach()
