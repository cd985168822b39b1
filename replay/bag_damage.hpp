#pragma once

/// @file
/// A part of a bag file that could not be read. Field bags are cut by crashes and full disks,
/// and now and then hold a chunk that no longer decompresses; the reader keeps what is readable
/// and says what it skipped.

#include <cstdint>
#include <string>

#include "pipeline/inputs.hpp"

namespace pccbf::replay {

/// One unreadable part of a bag; the messages in it are missing from the replay.
struct BagDamage {
  std::uint64_t offset_bytes = 0;  ///< Where the unreadable part starts in the file.
  TimeNs start_ns = -1;            ///< Receive-time span of the messages it held (-1: unknown,
  TimeNs end_ns = -1;              ///< e.g. the rest of a cut file).
  std::string what;                ///< What is wrong there, one line without the file name.
};

}  // namespace pccbf::replay
