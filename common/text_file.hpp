#pragma once

/// @file
/// Small reads of text files the tool wrote, such as a child run's log.

#include <string>

namespace pccbf {

/// The last non-empty line of the file at `path`; "" when it has none or cannot be read.
std::string LastLineOf(const std::string& path);

}  // namespace pccbf
