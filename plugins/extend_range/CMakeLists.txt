ipem_add_plugin(extend_range
  SOURCES extend_range_plugin.cc extend_range.cc
  LIBS ipem_plugins_common)
