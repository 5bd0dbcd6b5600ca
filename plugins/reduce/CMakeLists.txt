ipem_add_plugin(reduce
  SOURCES reduce_plugin.cc reduce.cc closed_world.cc reachability.cc
  LIBS ipem_plugins_common)
