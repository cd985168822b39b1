// `pccbf info BAG... [--json] [--topic role:=/name]... [--camera-ns NS]`: what `rosbag info`
// shows about each bag, then the ZED2i section: which inputs of a replay are present, with their
// encodings, resolutions and measured rates, and what the missing ones mean for a replay. "can
// run" means the replay's own checks pass on the first depth and camera_info messages
// (replay/replay_preflight.hpp), and the person boxes line says what the default
// detector.person_source would use.
//
// Text output follows `rosbag info`'s layout (times in UTC, so output does not depend on the
// machine); --json prints one JSON document, an array when several bags are given. A bag that
// cannot be read gives one line "pccbf: error: FILE: what is wrong; what to do" and exit code 1;
// the other bags are still reported.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.hpp"
#include "analysis/parameters.hpp"
#include "cli/topic_options.hpp"
#include "common/error.hpp"
#include "pipeline/camera_config.hpp"
#include "pipeline/detector_config.hpp"
#include "replay/bag_info.hpp"
#include "replay/replay_preflight.hpp"
#include "replay/topic_profile.hpp"

namespace pccbf::cli {
namespace {

using replay::BagInfo;
using replay::ResolvedRole;
using replay::Role;
using replay::TopicInfo;
using replay::TopicProfile;
using json = nlohmann::ordered_json;

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));

std::string Format(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

// The same units as `rosbag info`: KB = 1024 bytes, one decimal.
std::string HumanSize(double bytes) {
  static const char* const kUnits[] = {"KB", "MB", "GB", "TB", "PB"};
  for (const char* unit : kUnits) {
    bytes /= 1024.0;
    if (bytes < 1024.0) return Format("%.1f %s", bytes, unit);
  }
  return "-";
}

std::string HumanRate(double hz) {
  static const char* const kUnits[] = {"Hz", "kHz", "MHz", "GHz"};
  for (const char* unit : kUnits) {
    if (hz < 1000.0) return Format("%.1f %s", hz, unit);
    hz /= 1000.0;
  }
  return "-";
}

std::string HumanDuration(double duration_s) {
  const int minutes = static_cast<int>(duration_s / 60);
  const int hours = minutes / 60;
  const double seconds = std::fmod(duration_s, 60.0);
  if (hours > 0) {
    return Format("%dhr %d:%02ds (%ds)", hours, minutes % 60, static_cast<int>(seconds),
                  static_cast<int>(duration_s));
  }
  if (minutes > 0) return Format("%d:%02ds (%ds)", minutes, static_cast<int>(seconds), static_cast<int>(duration_s));
  return Format("%.1fs", duration_s);
}

// "Mar 31 2014 19:24:47.84 (1396293887.84)", in UTC.
std::string HumanTime(TimeNs stamp_ns) {
  const std::time_t seconds = static_cast<std::time_t>(stamp_ns / 1000000000);
  const int centis = static_cast<int>((stamp_ns % 1000000000) / 10000000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char date[64];
  std::strftime(date, sizeof(date), "%b %d %Y %H:%M:%S", &utc);
  return Format("%s.%02d (%lld.%02d)", date, centis, static_cast<long long>(seconds), centis);
}

std::string Percent(std::uint64_t part, std::uint64_t whole) {
  return Format("%.2f%%", whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole));
}

std::size_t MaxWidth(const std::vector<std::string>& texts) {
  std::size_t width = 0;
  for (const std::string& text : texts) width = std::max(width, text.size());
  return width;
}

std::string PadRight(const std::string& text, std::size_t width) {
  return text + std::string(width > text.size() ? width - text.size() : 0, ' ');
}

std::string PadLeft(const std::string& text, std::size_t width) {
  return std::string(width > text.size() ? width - text.size() : 0, ' ') + text;
}

// "32FC1 64x36 @ 15.0 Hz"-style facts about a topic, as far as they are known.
std::string TopicFacts(const TopicInfo& topic) {
  std::string facts;
  const auto add = [&](const std::string& fact) { facts += (facts.empty() ? "" : ", ") + fact; };
  if (!topic.encoding.empty()) add(topic.encoding);
  if (topic.width_px > 0) add(std::to_string(topic.width_px) + "x" + std::to_string(topic.height_px));
  add(std::to_string(topic.num_messages) + (topic.num_messages == 1 ? " msg" : " msgs"));
  if (topic.rate_hz > 0) add(HumanRate(topic.rate_hz));
  return facts;
}

// The `rosbag info` part, as rows of (field, value).
std::vector<std::pair<std::string, std::string>> BagRows(const BagInfo& info) {
  std::vector<std::pair<std::string, std::string>> rows;
  rows.emplace_back("path", info.path);
  rows.emplace_back("version", info.version);
  if (!info.has_records) {
    rows.emplace_back("size", HumanSize(static_cast<double>(info.size_bytes)));
    return rows;
  }
  rows.emplace_back("duration", HumanDuration(info.duration_s));
  rows.emplace_back("start", HumanTime(info.start_ns));
  rows.emplace_back("end", HumanTime(info.end_ns));
  rows.emplace_back("size", HumanSize(static_cast<double>(info.size_bytes)));
  rows.emplace_back("messages", std::to_string(info.num_messages));
  std::string compression;
  bool any_compressed = false;
  for (const replay::CompressionInfo& kind : info.compressions) {
    compression += compression.empty() ? "" : ", ";
    compression += Format("%s [%llu/%llu chunks", kind.name.c_str(),
                          static_cast<unsigned long long>(kind.num_chunks),
                          static_cast<unsigned long long>(info.num_chunks));
    if (kind.name != "none") {
      compression += "; " + Percent(kind.compressed_bytes, kind.uncompressed_bytes);
      any_compressed = true;
    }
    compression += "]";
  }
  rows.emplace_back("compression", compression.empty() ? "none" : compression);
  if (any_compressed) {
    const std::string whole = HumanSize(static_cast<double>(info.uncompressed_bytes));
    const std::string stored = HumanSize(static_cast<double>(info.compressed_bytes));
    const std::size_t width = std::max(whole.size(), stored.size());
    std::string whole_row = PadLeft(whole, width);
    std::string stored_row = PadLeft(stored, width);
    if (info.duration_s > 0) {
      const std::string whole_rate = HumanSize(static_cast<double>(info.uncompressed_bytes) / info.duration_s);
      const std::string stored_rate = HumanSize(static_cast<double>(info.compressed_bytes) / info.duration_s);
      const std::size_t rate_width = std::max(whole_rate.size(), stored_rate.size());
      whole_row += " @ " + PadLeft(whole_rate, rate_width) + "/s";
      stored_row += " @ " + PadLeft(stored_rate, rate_width) + "/s (" +
                    Percent(info.compressed_bytes, info.uncompressed_bytes) + ")";
    }
    rows.emplace_back("uncompressed", whole_row);
    rows.emplace_back("compressed", stored_row);
  }
  std::vector<std::string> type_names, topic_names, counts, rates;
  for (const replay::TypeInfo& type : info.types) type_names.push_back(type.datatype);
  for (const TopicInfo& topic : info.topics) {
    topic_names.push_back(topic.name);
    counts.push_back(std::to_string(topic.num_messages));
    if (topic.rate_hz > 0) rates.push_back(HumanRate(topic.rate_hz));
  }
  const std::size_t type_width = MaxWidth(type_names);
  for (std::size_t i = 0; i < info.types.size(); ++i) {
    rows.emplace_back(i == 0 ? "types" : "", PadRight(info.types[i].datatype, type_width) + " [" +
                                                 info.types[i].md5sum + "]");
  }
  for (std::size_t i = 0; i < info.topics.size(); ++i) {
    const TopicInfo& topic = info.topics[i];
    std::string line = PadRight(topic.name, MaxWidth(topic_names)) + "   " +
                       PadLeft(counts[i], MaxWidth(counts)) + (topic.num_messages > 1 ? " msgs" : " msg ");
    if (!rates.empty()) {
      line += topic.rate_hz > 0 ? " @ " + PadLeft(HumanRate(topic.rate_hz), MaxWidth(rates))
                                : "   " + std::string(MaxWidth(rates), ' ');
    }
    line += " : " + PadRight(topic.datatype, type_width);
    if (topic.num_connections > 1) line += Format(" (%d connections)", topic.num_connections);
    rows.emplace_back(i == 0 ? "topics" : "", line);
  }
  return rows;
}

std::string RoleLine(const ResolvedRole& role, const BagInfo& info) {
  if (!role.present) return "missing" + (role.note.empty() ? "" : " (" + role.note + ")");
  std::string line = role.topic + " (" + role.datatype;
  if (role.datatype.find("Image") != std::string::npos) line += std::string(", ") + replay::VariantName(role.variant);
  if (const TopicInfo* topic = info.topic(role.topic)) line += ", " + TopicFacts(*topic);
  line += ")";
  if (role.remapped) line += " [remapped]";
  for (const std::string& ignored : role.ignored) line += "; ignored " + ignored;
  return line;
}

// What the replay's checks (with the default camera config) and the default person source say
// about a bag.
struct Readiness {
  std::vector<std::string> problems;   // Checks the first messages fail.
  pipeline::PersonSourceChoice person;
  bool can_replay = false;
};

Readiness CheckReadiness(const std::string& path, const TopicProfile& profile) {
  Readiness readiness;
  const analysis::ResolvedParameters defaults = analysis::ResolveParameters({});
  const pipeline::CameraConfig& camera = defaults.values().camera;
  CameraIntrinsics configured;
  configured.width_px = camera.width_px;
  configured.height_px = camera.height_px;
  readiness.problems = replay::PreflightProblems(path, profile, configured);
  const pipeline::DetectorConfig& detector = defaults.values().detector;
  readiness.person = pipeline::ResolvePersonSource(detector.person_source, detector.model_path,
                                                   profile.role(Role::kDetections).present,
                                                   profile.role(Role::kColor).present);
  readiness.can_replay = replay::CanReplay(profile) && readiness.problems.empty();
  return readiness;
}

std::string InfoText(const BagInfo& info, const TopicProfile& profile, const Readiness& readiness) {
  std::string text;
  const auto rows = BagRows(info);
  std::size_t width = 0;
  for (const auto& row : rows) width = std::max(width, row.first.size() + 1);
  for (const auto& row : rows) {
    text += PadRight(row.first.empty() ? "" : row.first + ":", width) + " " + row.second + "\n";
  }
  text += "\nZED2i inputs (camera " + profile.camera + ", prefix " + profile.prefix + "):\n";
  for (const std::string& other : profile.other_prefixes) {
    text += "  another camera: " + other + " (choose it with --camera-ns " + other.substr(0, other.size() - 1) + ")\n";
  }
  std::vector<std::string> names;
  for (Role role : replay::AllRoles()) names.push_back(replay::RoleName(role));
  for (Role role : replay::AllRoles()) {
    text += "  " + PadRight(std::string(replay::RoleName(role)) + ":", MaxWidth(names) + 1) + " " +
            RoleLine(profile.role(role), info) + "\n";
  }
  text += std::string("replay:      ") +
          (readiness.can_replay          ? "can run"
           : replay::CanReplay(profile) ? "cannot run (its first messages fail the replay's checks)"
                                        : "cannot run (it needs depth and odometry or pose)") +
          "\n";
  for (const std::string& problem : readiness.problems) text += "  - " + problem + "\n";
  for (const replay::ReplayConsequence& line : replay::ReplayConsequences(profile)) text += "  - " + line.text + "\n";
  text += "person boxes: " + readiness.person.reason + "\n";
  return text;
}

json TopicJson(const TopicInfo& topic) {
  json out = {{"topic", topic.name},          {"type", topic.datatype},
              {"messages", topic.num_messages}, {"connections", topic.num_connections},
              {"first_ns", topic.first_ns},     {"last_ns", topic.last_ns},
              {"rate_hz", topic.rate_hz}};
  if (!topic.encoding.empty()) out["encoding"] = topic.encoding;
  if (topic.width_px > 0) {
    out["width_px"] = topic.width_px;
    out["height_px"] = topic.height_px;
  }
  return out;
}

json ProfileJson(const BagInfo& info, const TopicProfile& profile, const Readiness& readiness) {
  json roles = json::array();
  json missing = json::array();
  for (Role r : replay::AllRoles()) {
    const ResolvedRole& role = profile.role(r);
    json entry = {{"role", replay::RoleName(r)}, {"present", role.present}, {"remapped", role.remapped}};
    if (role.present) {
      entry["topic"] = role.topic;
      entry["type"] = role.datatype;
      entry["variant"] = replay::VariantName(role.variant);
      if (const TopicInfo* topic = info.topic(role.topic)) {
        json facts = TopicJson(*topic);
        for (const char* key : {"messages", "rate_hz", "encoding", "width_px", "height_px"}) {
          if (facts.contains(key)) entry[key] = facts[key];
        }
      }
    } else {
      missing.push_back(replay::RoleName(r));
    }
    entry["ignored"] = role.ignored;
    if (!role.note.empty()) entry["note"] = role.note;
    roles.push_back(entry);
  }
  json consequences = json::array();
  for (const replay::ReplayConsequence& c : replay::ReplayConsequences(profile)) consequences.push_back(c.text);
  return {{"camera", profile.camera},
          {"prefix", profile.prefix},
          {"other_prefixes", profile.other_prefixes},
          {"can_replay", readiness.can_replay},
          {"problems", readiness.problems},
          {"person_source", {{"source", pipeline::PersonSourceName(readiness.person.source)},
                             {"reason", readiness.person.reason}}},
          {"roles", roles},
          {"missing", missing},
          {"consequences", consequences}};
}

json InfoJson(const BagInfo& info, const TopicProfile& profile, const Readiness& readiness) {
  json compressions = json::array();
  for (const replay::CompressionInfo& kind : info.compressions) {
    compressions.push_back({{"name", kind.name},
                            {"chunks", kind.num_chunks},
                            {"uncompressed_bytes", kind.uncompressed_bytes},
                            {"compressed_bytes", kind.compressed_bytes}});
  }
  json types = json::array();
  for (const replay::TypeInfo& type : info.types) types.push_back({{"type", type.datatype}, {"md5", type.md5sum}});
  json topics = json::array();
  for (const TopicInfo& topic : info.topics) topics.push_back(TopicJson(topic));
  return {{"path", info.path},
          {"version", info.version},
          {"size_bytes", info.size_bytes},
          {"has_records", info.has_records},
          {"start_ns", info.start_ns},
          {"end_ns", info.end_ns},
          {"duration_s", info.duration_s},
          {"messages", info.num_messages},
          {"compression", info.compression},
          {"chunks", info.num_chunks},
          {"compressions", compressions},
          {"uncompressed_bytes", info.uncompressed_bytes},
          {"compressed_bytes", info.compressed_bytes},
          {"types", types},
          {"topics", topics},
          {"zed2i", ProfileJson(info, profile, readiness)}};
}

struct InfoOptions {
  std::vector<std::string> bags;
  std::vector<std::string> topic_remaps;
  std::string camera_ns;
  bool json = false;
};

void RunInfo(const InfoOptions& options) {
  const std::vector<replay::TopicRemap> remaps = replay::ParseTopicRemaps(options.topic_remaps);
  std::vector<std::string> failures;
  json documents = json::array();
  for (std::size_t i = 0; i < options.bags.size(); ++i) {
    BagInfo info;
    const Status status = replay::ReadBagInfo(options.bags[i], &info);
    if (!status.ok()) {
      failures.push_back(status.message());
      documents.push_back({{"path", options.bags[i]}, {"error", status.message()}});
      continue;
    }
    const TopicProfile profile = replay::ResolveTopicProfile(info.topic_types(), remaps, options.camera_ns);
    const Readiness readiness = CheckReadiness(options.bags[i], profile);
    if (options.json) {
      documents.push_back(InfoJson(info, profile, readiness));
    } else {
      std::cout << (i == 0 ? "" : "\n") << InfoText(info, profile, readiness);
    }
  }
  if (options.json && !(options.bags.size() == 1 && !failures.empty())) {
    std::cout << (options.bags.size() == 1 ? documents[0] : documents).dump(2) << "\n";
  }
  std::cout.flush();
  if (failures.empty()) return;
  // Every failure gets its line; the last one goes through main, which sets the exit code.
  for (std::size_t i = 0; i + 1 < failures.size(); ++i) std::fprintf(stderr, "pccbf: error: %s\n", failures[i].c_str());
  ThrowInputError(failures.back());
}

}  // namespace

void AddInfoCommand(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* command = app.add_subcommand(
      "info", "Show what bags hold, like `rosbag info`, and which ZED2i inputs a replay would use");
  command->add_option("bags", options->bags, "ROS 1 bag files")->required();
  command->add_flag("--json", options->json, "Print one JSON document (an array for several bags)");
  AddTopicOptions(*command, &options->topic_remaps, &options->camera_ns);
  command->callback([options] { RunInfo(*options); });
}

}  // namespace pccbf::cli
