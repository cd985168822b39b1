#include "common/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "common/error.hpp"

namespace pccbf {

namespace {

std::string TemporaryPathFor(const std::string& path) {
  const std::filesystem::path target(path);
  return (target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(::getpid())))
      .string();
}

}  // namespace

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temporary_path_(TemporaryPathFor(path_)), registration_(temporary_path_) {
  stream_.open(temporary_path_, std::ios::binary | std::ios::trunc);
  PCCBF_THROW_UNLESS(stream_.is_open(), kInput,
                     path_ + ": cannot create the file: " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  stream_.close();
  std::remove(temporary_path_.c_str());
}

void AtomicFile::Commit() {
  stream_.flush();
  const bool written = static_cast<bool>(stream_);
  stream_.close();
  PCCBF_THROW_UNLESS(written, kInput, path_ + ": writing failed (disk full?)");
  PCCBF_THROW_UNLESS(std::rename(temporary_path_.c_str(), path_.c_str()) == 0, kInput,
                     path_ + ": cannot move the finished file into place: " + std::strerror(errno));
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  AtomicFile file(path);
  file.stream() << contents;
  file.Commit();
}

}  // namespace pccbf
