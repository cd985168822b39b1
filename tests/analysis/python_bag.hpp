#pragma once

// Bags written by Debian's python3-rosbag, as a driver's recorder writes them: messages in
// the order and at the receive times given, /tf_static latched, any stamp. The message
// classes are generated at run time by genpy from the full definitions that the ROS C++
// headers carry (the same text rosbag stores), because Debian ships no Python sensor_msgs.
//
// Usage:
//   PythonBag bag;
//   bag.Add("/zed2i/zed_node/depth/depth_registered", 100 * kSecond, DepthImage(...));
//   bag.Write(dir / "run.bag");

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ros/message_traits.h>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::testing {

constexpr TimeNs kSecondNs = 1000000000;

// One message to write: its topic, ROS type, receive time and fields.
struct PythonBagMessage {
  std::string topic;
  std::string type;
  TimeNs receive_ns = 0;
  nlohmann::json fields;
  bool latched = false;
};

// The script: builds each message from its JSON fields and writes it at its receive time.
inline const char* PythonBagScript() {
  return R"PY(
import json, struct, sys
import genpy, genpy.dynamic, rosbag

spec = json.load(open(sys.argv[1]))
classes = {}
for name, definition in spec["types"].items():
    classes.update(genpy.dynamic.generate_dynamic(name, definition))

def fill(msg, fields):
    for key, value in fields.items():
        if key == "data_f32":
            msg.data = struct.pack("<%df" % len(value), *[float(v) for v in value])
        elif key == "data_u8":
            msg.data = bytes(value)
        elif isinstance(value, dict):
            fill(getattr(msg, key), value)
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            item_type = msg._slot_types[msg.__slots__.index(key)][:-2]
            items = []
            for item in value:
                sub = classes[item_type]()
                fill(sub, item)
                items.append(sub)
            setattr(msg, key, items)
        else:
            setattr(msg, key, value)

with rosbag.Bag(sys.argv[2], "w") as bag:
    for m in spec["messages"]:
        msg = classes[m["type"]]()
        fill(msg, m["fields"])
        header = None
        if m["latched"]:
            header = {"topic": m["topic"], "type": msg._type, "md5sum": msg._md5sum,
                      "message_definition": msg._full_text, "latching": "1", "callerid": "/recorder"}
        t = genpy.Time(m["receive_ns"] // 1000000000, m["receive_ns"] % 1000000000)
        bag.write(m["topic"], msg, t, connection_header=header)
)PY";
}

template <typename Msg>
void AddDefinition(nlohmann::json* types) {
  (*types)[ros::message_traits::datatype<Msg>()] = ros::message_traits::definition<Msg>();
}

// Collects messages and writes them with python3-rosbag.
class PythonBag {
 public:
  void Add(const std::string& topic, const std::string& type, TimeNs receive_ns, nlohmann::json fields,
           bool latched = false) {
    messages_.push_back({topic, type, receive_ns, std::move(fields), latched});
  }

  void Write(const std::filesystem::path& path) const {
    nlohmann::json types = nlohmann::json::object();
    AddDefinition<sensor_msgs::Image>(&types);
    AddDefinition<sensor_msgs::CameraInfo>(&types);
    AddDefinition<nav_msgs::Odometry>(&types);
    AddDefinition<tf2_msgs::TFMessage>(&types);
    nlohmann::json spec = {{"types", types}, {"messages", nlohmann::json::array()}};
    for (const PythonBagMessage& m : messages_) {
      spec["messages"].push_back(
          {{"topic", m.topic}, {"type", m.type}, {"receive_ns", m.receive_ns}, {"fields", m.fields}, {"latched", m.latched}});
    }
    const std::filesystem::path spec_path = path.string() + ".json";
    const std::filesystem::path script_path = path.string() + ".py";
    std::ofstream(spec_path) << spec.dump();
    std::ofstream(script_path) << PythonBagScript();
    const ProcessResult run = RunProcess({"/usr/bin/python3", script_path.string(), spec_path.string(), path.string()});
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }

 private:
  std::vector<PythonBagMessage> messages_;
};

inline nlohmann::json Stamp(TimeNs stamp_ns) {
  return {{"secs", stamp_ns / kSecondNs}, {"nsecs", stamp_ns % kSecondNs}};
}

inline nlohmann::json Header(TimeNs stamp_ns, const std::string& frame_id) {
  return {{"stamp", Stamp(stamp_ns)}, {"frame_id", frame_id}};
}

// A 32FC1 image; values may be NaN or +-inf (written as text, which JSON cannot hold otherwise).
inline nlohmann::json DepthImage32(TimeNs stamp_ns, const std::string& frame_id, int width_px, int height_px,
                                   const std::vector<float>& depth_m) {
  nlohmann::json values = nlohmann::json::array();
  for (float d : depth_m) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.9g", static_cast<double>(d));
    values.push_back(text);
  }
  return {{"header", Header(stamp_ns, frame_id)}, {"height", height_px}, {"width", width_px},
          {"encoding", "32FC1"}, {"is_bigendian", 0}, {"step", 4 * width_px}, {"data_f32", values}};
}

// A camera_info with K = [f 0 cx; 0 f cy; 0 0 1] and distortion D.
inline nlohmann::json CameraInfo(TimeNs stamp_ns, const std::string& frame_id, int width_px, int height_px,
                                 double f_px, const std::vector<double>& d = {0, 0, 0, 0, 0}) {
  return {{"header", Header(stamp_ns, frame_id)},
          {"height", height_px},
          {"width", width_px},
          {"distortion_model", "plumb_bob"},
          {"D", d},
          {"K", {f_px, 0.0, 0.5 * width_px, 0.0, f_px, 0.5 * height_px, 0.0, 0.0, 1.0}},
          {"R", {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}},
          {"P", {f_px, 0.0, 0.5 * width_px, 0.0, 0.0, f_px, 0.5 * height_px, 0.0, 0.0, 0.0, 1.0, 0.0}}};
}

// A robot standing at x_m, facing +x.
inline nlohmann::json Odometry(TimeNs stamp_ns, double x_m) {
  return {{"header", Header(stamp_ns, "odom")},
          {"child_frame_id", "base_link"},
          {"pose", {{"pose", {{"position", {{"x", x_m}}}, {"orientation", {{"w", 1.0}}}}}}}};
}

// One transform P -> C: translation p and quaternion (x, y, z, w) as given, unnormalised.
inline nlohmann::json Transform(TimeNs stamp_ns, const std::string& parent, const std::string& child,
                                const Eigen::Vector3d& p, const Eigen::Vector4d& q_xyzw) {
  return {{"header", Header(stamp_ns, parent)},
          {"child_frame_id", child},
          {"transform",
           {{"translation", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
            {"rotation", {{"x", q_xyzw[0]}, {"y", q_xyzw[1]}, {"z", q_xyzw[2]}, {"w", q_xyzw[3]}}}}}};
}

inline nlohmann::json TfMessage(const std::vector<nlohmann::json>& transforms) {
  return {{"transforms", transforms}};
}

// The REP 103 optical rotation (z forward, x right, y down) in a body frame, as (x, y, z, w).
inline Eigen::Vector4d OpticalQuaternion() {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Quaterniond q(r);
  return {q.x(), q.y(), q.z(), q.w()};
}

}  // namespace pccbf::testing
