#pragma once

// Reading back what a samples/ test wrote: every message of one topic, in bag order.

#include <memory>
#include <string>
#include <vector>

#include "replay/bag_reader.hpp"

namespace pccbf::testing {

inline std::vector<replay::RawMessage> ReadTopic(const std::string& path, const std::string& topic) {
  replay::BagReader reader(path);
  std::unique_ptr<replay::MessageSource> source = reader.Messages({topic});
  std::vector<replay::RawMessage> messages;
  replay::RawMessage message;
  while (source->Next(&message)) messages.push_back(message);
  return messages;
}

}  // namespace pccbf::testing
