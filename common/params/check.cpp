#include "common/params/check.hpp"

#include <cctype>

#include "common/error.hpp"
#include "common/params/param_table.hpp"

namespace pccbf::params {

std::string Key(const char* section, const char* field) {
  return std::string(section) + "." + field;
}

void CheckOrder(const std::string& lo_key, double lo_value, Order order, const std::string& hi_key,
                double hi_value, const std::string& why) {
  const bool ok = order == Order::kLess ? lo_value < hi_value : lo_value <= hi_value;
  if (!ok) {
    ThrowConfigError("invalid parameters: " + hi_key + " = " + NumberText(hi_value) + " must be " +
                     (order == Order::kLess ? ">" : ">=") + " " + lo_key + " = " +
                     NumberText(lo_value) + " (" + why + ")");
  }
}

void CheckRule(bool ok, const std::string& key, const std::string& value_text, const std::string& rule) {
  if (!ok) ThrowConfigError("invalid parameter: " + key + " = " + value_text + ": " + rule);
}

bool IsHexColor(const std::string& text) {
  if (text.size() != 7 || text[0] != '#') return false;
  for (std::size_t i = 1; i < text.size(); ++i) {
    if (!std::isxdigit(static_cast<unsigned char>(text[i]))) return false;
  }
  return true;
}

}  // namespace pccbf::params
