ipem_add_plugin(expand
  SOURCES expand_plugin.cc expand.cc
  LIBS ipem_plugins_common)
