#pragma once

/// @file
/// A ROS 1 bag being written with the rosbag C++ API, whose failures are pccbf errors that name
/// the file. rosbag's own exceptions name neither the file nor the cause ("Error seeking"), and
/// its destructor retries a close that failed, which throws again from a destructor and ends
/// the process; a full disk must instead give one clear line and leave no partial file.
///
/// @code
///   PartialFile partial(target);            // common/atomic_file.hpp
///   BagOutput bag(partial.path(), target);  // messages name `target`
///   bag.Write("/cmd_vel", receive_ns, twist);
///   bag.Close();
///   partial.Commit();
/// @endcode
///
/// For .cpp files only: the header includes rosbag.

#include <rosbag/bag.h>

#include <exception>
#include <memory>
#include <string>

#include "pipeline/inputs.hpp"

namespace pccbf::replay {

class BagOutput {
 public:
  /// Creates the bag at `path` for writing, LZ4-compressed when `use_lz4`; `name` is the file
  /// the messages name (the target of a PartialFile; "" for `path` itself).
  /// @throws pccbf::Error (kOutput) "NAME: cannot create the bag (...)".
  BagOutput(const std::string& path, const std::string& name, bool use_lz4);
  /// Closes the bag if it is still open, without throwing.
  ~BagOutput();
  BagOutput(const BagOutput&) = delete;
  BagOutput& operator=(const BagOutput&) = delete;

  /// Writes one message at bag time `receive_ns`.
  /// @throws pccbf::Error (kOutput) "NAME: cannot write the bag (...; is the disk full?)".
  template <typename M>
  void Write(const std::string& topic, TimeNs receive_ns, const M& message) {
    ros::Time time;
    time.fromNSec(static_cast<std::uint64_t>(receive_ns));
    try {
      bag_->write(topic, time, message);
    } catch (const std::exception& e) {
      Fail("write", e);
    }
  }

  /// Writes the index and closes the file; a no-op once closed.
  /// @throws pccbf::Error (kOutput) "NAME: cannot finish the bag (...; is the disk full?)".
  void Close();

 private:
  [[noreturn]] void Fail(const char* doing, const std::exception& cause);

  std::string name_;
  std::unique_ptr<rosbag::Bag> bag_;  // Null once closed, or abandoned after a failed close.
};

}  // namespace pccbf::replay
