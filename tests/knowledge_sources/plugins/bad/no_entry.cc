// A shared library that is no ipem plugin: it exports a function, but not
// the entry point ipem_plugin_info.

#include <boost/config.hpp>

extern "C" BOOST_SYMBOL_EXPORT int ipem_plugin_information() { return 42; }
