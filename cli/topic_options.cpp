#include "cli/topic_options.hpp"

#include <CLI/CLI.hpp>

#include "replay/topic_profile.hpp"

namespace pccbf::cli {

void AddTopicOptions(CLI::App& command, std::vector<std::string>* remaps, std::string* camera_ns) {
  if (remaps != nullptr) {
    std::string roles;
    for (replay::Role role : replay::AllRoles()) roles += (roles.empty() ? "" : ", ") + std::string(replay::RoleName(role));
    // allow_extra_args(false): one value per occurrence, so a BAG after it stays positional.
    command
        .add_option("--topic", *remaps,
                    "Remap a role to a topic of the bag, ROLE:=/TOPIC, repeatable (roles: " + roles + ")")
        ->allow_extra_args(false)
        ->type_name("ROLE:=/TOPIC");
  }
  command
      .add_option("--camera-ns", *camera_ns,
                  "Namespace of the camera's topics, e.g. /robot1/zed2i/zed_node (default: a ZED2i or ZED2 "
                  "camera found under any namespace)")
      ->type_name("NS");
}

}  // namespace pccbf::cli
