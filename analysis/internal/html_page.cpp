#include "analysis/internal/html_page.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/data_dir.hpp"
#include "common/error.hpp"

namespace pccbf::analysis::internal {

std::string ReadShippedText(const std::string& relative, const std::string& page) {
  const std::filesystem::path path = ShippedDataDir() / relative;
  std::ifstream in(path, std::ios::binary);
  PCCBF_THROW_UNLESS(in.good(), kInput,
                     path.string() + ": missing; " + page + " inlines it (reinstall pccbf or rebuild the build tree)");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string ScriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    out += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') out += "\\";
  }
  return out;
}

std::string UplotPageHead(const std::string& title, const std::string& style, const std::string& page) {
  return "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + title +
         "</title>\n<!-- uPlot 1.6.32, MIT licence (c) Leon Sorokin: share/pccbf/uplot/LICENSE -->\n<style>" +
         ReadShippedText("uplot/uPlot.min.css", page) + style + "</style>\n<script>" +
         ReadShippedText("uplot/uPlot.iife.min.js", page) + "</script>\n</head><body>\n";
}

}  // namespace pccbf::analysis::internal
