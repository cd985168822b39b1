#pragma once

// What the report pages (report.html, whatif.html) share: the vendored uPlot, read from the
// shipped data, and JSON made safe to sit inside a <script> element.

#include <string>

namespace pccbf::analysis::internal {

// The text of share/pccbf/`relative` (common/data_dir.hpp). `page` names the page that needs
// it, for the error.
// @throws pccbf::Error (kInput) naming the file when it is missing.
std::string ReadShippedText(const std::string& relative, const std::string& page);

// `json` with every "</" written "<\/", so that it cannot close its <script> early.
std::string ScriptSafe(const std::string& json);

// The <head> of a page with uPlot inlined (so that it opens offline), its licence noted, and
// `style` after uPlot's own CSS; ends with "</head><body>\n".
std::string UplotPageHead(const std::string& title, const std::string& style, const std::string& page);

}  // namespace pccbf::analysis::internal
