#pragma once
// The one header a plugin includes: the knowledge source, strategy and
// option interfaces, the paper's flaw classes by name (flaw_classes.h), the
// blackboard they work on, and the versioned entry
// point through which the host finds a plugin (after LLVM's pass plugins).
//
// A plugin is a shared library exporting, with C linkage,
//
//   ipem::knowledge_sources::PluginInfo ipem_plugin_info();
//
// which returns the API version it was built for, its name and version and a
// callback. The host checks the version before anything else, then calls the
// callback once with its Registrar; the plugin registers each of its
// knowledge sources and strategies there, explicitly (never from static
// constructors). IPEM_PLUGIN below writes the entry point. See
// docs/plugins.md.

#include <boost/config.hpp>

#include <cstdint>

#include "blackboard/events.h"
#include "blackboard/plan.h"
#include "blackboard/plan_changes.h"
#include "blackboard/plan_types.h"
#include "blackboard/schema.h"
#include "knowledge_sources/flaw_classes.h"
#include "knowledge_sources/knowledge_source.h"
#include "knowledge_sources/options.h"
#include "knowledge_sources/strategy.h"

namespace ipem::knowledge_sources {

// Goes up whenever PluginInfo, Registrar or an interface a plugin implements
// or calls changes. `api_version` stays PluginInfo's first field so that a
// host can read it from a plugin of any version.
inline constexpr std::uint32_t kPluginApiVersion = 7;

// The host's side of registration. Names must be unique per kind across all
// loaded plugins; the host refuses the whole plugin otherwise.
class BOOST_SYMBOL_VISIBLE Registrar {
 public:
  virtual ~Registrar();
  virtual void add_knowledge_source(KnowledgeSourceInfo info, KnowledgeSourceFactory factory) = 0;
  virtual void add_strategy(StrategyInfo info, StrategyFactory factory) = 0;
};

// What the entry point returns. The strings must be static (the host copies
// them at once, but a plugin cannot know when).
struct PluginInfo {
  std::uint32_t api_version = 0;
  const char* name = nullptr;
  const char* version = nullptr;
  void (*register_plugin)(Registrar& registrar) = nullptr;
};

}  // namespace ipem::knowledge_sources

// ipem_add_plugin (cmake/IpemPlugin.cmake) passes the API version CMake
// believes in; a mismatch means the CMake module and these headers disagree.
#if defined(IPEM_PLUGIN_API_VERSION)
static_assert(IPEM_PLUGIN_API_VERSION == ipem::knowledge_sources::kPluginApiVersion,
              "cmake/IpemPlugin.cmake and knowledge_sources/plugin_api.h disagree on the "
              "plugin API version");
#endif

#define IPEM_PLUGIN_DETAIL_CAT2(a, b) a##b
#define IPEM_PLUGIN_DETAIL_CAT(a, b) IPEM_PLUGIN_DETAIL_CAT2(a, b)

// The uniquely named C++ function a static build of plugin ID defines instead
// of the C entry point, so that one test can link several plugins
// statically: IPEM_DECLARE_STATIC_PLUGIN(count_demo) declares
// `PluginInfo ipem_plugin_info_count_demo();` for registry.register_static.
#define IPEM_STATIC_PLUGIN_INFO(id) IPEM_PLUGIN_DETAIL_CAT(ipem_plugin_info_, id)
#define IPEM_DECLARE_STATIC_PLUGIN(id) \
  ::ipem::knowledge_sources::PluginInfo IPEM_STATIC_PLUGIN_INFO(id)()

// IPEM_PLUGIN("my-plugin", "1.0", &register_my_plugin) at namespace scope, in
// exactly one source file of the plugin, defines its entry point. Built by
// ipem_add_plugin, the MODULE gets the exported C function ipem_plugin_info
// and the STATIC library (IPEM_PLUGIN_STATIC) gets
// ipem_plugin_info_<ID>() instead, ID being the name given to
// ipem_add_plugin (IPEM_PLUGIN_ID).
#if defined(IPEM_PLUGIN_STATIC)
#if !defined(IPEM_PLUGIN_ID)
#error "IPEM_PLUGIN_STATIC needs IPEM_PLUGIN_ID (ipem_add_plugin defines both)"
#endif
#define IPEM_PLUGIN(name, version, register_fn)                                                \
  IPEM_DECLARE_STATIC_PLUGIN(IPEM_PLUGIN_ID);                                                  \
  IPEM_DECLARE_STATIC_PLUGIN(IPEM_PLUGIN_ID) {                                                 \
    return ::ipem::knowledge_sources::PluginInfo{::ipem::knowledge_sources::kPluginApiVersion, \
                                                 (name), (version), (register_fn)};            \
  }
#else
#define IPEM_PLUGIN(name, version, register_fn)                                                \
  extern "C" BOOST_SYMBOL_EXPORT ::ipem::knowledge_sources::PluginInfo ipem_plugin_info();     \
  extern "C" BOOST_SYMBOL_EXPORT ::ipem::knowledge_sources::PluginInfo ipem_plugin_info() {    \
    return ::ipem::knowledge_sources::PluginInfo{::ipem::knowledge_sources::kPluginApiVersion, \
                                                 (name), (version), (register_fn)};            \
  }
#endif
