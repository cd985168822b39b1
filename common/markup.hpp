#pragma once

/// @file
/// Text for XML and HTML documents the tool writes (JUnit summaries, report pages).

#include <string>

namespace pccbf {

/// `text` with & < > " ' written as entities, safe in element content and quoted attributes.
std::string MarkupEscaped(const std::string& text);

}  // namespace pccbf
