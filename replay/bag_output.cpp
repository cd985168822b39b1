#include "replay/bag_output.hpp"

#include "common/error.hpp"

namespace pccbf::replay {

BagOutput::BagOutput(const std::string& path, const std::string& name, bool use_lz4)
    : name_(name.empty() ? path : name), bag_(std::make_unique<rosbag::Bag>()) {
  try {
    bag_->open(path, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    throw Error(ErrorKind::kOutput, name_ + ": cannot create the bag (" + e.what() + ")");
  }
  if (use_lz4) bag_->setCompression(rosbag::compression::LZ4);
}

BagOutput::~BagOutput() {
  try {
    Close();
  } catch (const Error&) {
    // The caller is unwinding from an earlier error, or dropped the bag unfinished; the
    // PartialFile it wrote into removes the file.
  }
}

void BagOutput::Close() {
  if (bag_ == nullptr) return;
  try {
    bag_->close();
  } catch (const std::exception& e) {
    // rosbag's destructor would retry the close and throw from a destructor: the object and
    // its descriptor are left to the process's end, which this error brings.
    static_cast<void>(bag_.release());
    Fail("finish", e);
  }
  bag_.reset();
}

void BagOutput::Fail(const char* doing, const std::exception& cause) {
  throw Error(ErrorKind::kOutput, name_ + ": cannot " + doing + " the bag (" + cause.what() + "; is the disk full?)");
}

}  // namespace pccbf::replay
