ipem_add_plugin(linearize
  SOURCES linearize_plugin.cc linearize.cc
  LIBS ipem_plugins_common)
