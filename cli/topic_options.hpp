#pragma once

/// @file
/// The options that choose a bag's topics, shared by info, replay and bench:
///   --topic ROLE:=/TOPIC      (repeatable; replay/topic_profile.hpp lists the roles)
///   --camera-ns NAMESPACE     (the camera's topics' namespace, e.g. /robot1/zed2i/zed_node;
///                              by default a ZED2i or ZED2 camera is found under any namespace)

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace pccbf::cli {

/// Adds --topic (when `remaps` is not null) and --camera-ns to `command`. The targets are not
/// owned and must outlive the parse.
void AddTopicOptions(CLI::App& command, std::vector<std::string>* remaps, std::string* camera_ns);

}  // namespace pccbf::cli
