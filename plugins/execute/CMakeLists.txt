ipem_add_plugin(execute
  SOURCES execute_plugin.cc execute.cc
  LIBS ipem_plugins_common)
