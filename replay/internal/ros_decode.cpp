#include "replay/internal/ros_decode.hpp"

#include <cstdio>

namespace pccbf::replay::internal {

MessageSchema CompiledSchema(const char* datatype, const char* definition) {
  MessageSchema schema;
  Status status = ParseMessageSchema(datatype, definition, &schema);
  if (!status.ok()) std::fprintf(stderr, "%s: %s\n", datatype, status.message().c_str());
  PCCBF_DEMAND(status.ok());
  return schema;
}

std::string CheckConnectionType(const RawMessage& message, const char* datatype, const char* md5,
                                const char* alias) {
  PCCBF_DEMAND(message.type != nullptr);
  const bool is_alias = alias != nullptr && message.type->datatype == alias;
  if (message.type->datatype != datatype && !is_alias) {
    return "type " + message.type->datatype + ", expected " + datatype;
  }
  if (message.type->md5sum != md5) {
    return "MD5 " + message.type->md5sum + " does not match " + message.type->datatype + " (" +
           md5 + ")";
  }
  return "";
}

}  // namespace pccbf::replay::internal
