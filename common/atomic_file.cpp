#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <streambuf>

#include "common/error.hpp"

namespace pccbf {

namespace {

std::string TemporaryPathFor(const std::string& path) {
  const std::filesystem::path target(path);
  return (target.parent_path() / ("." + target.filename().string() + ".partial-" + std::to_string(::getpid())))
      .string();
}

// A write buffer over a file descriptor that keeps the errno of its first failed write: a
// std::ofstream only says that something failed, not that the disk was full.
class FileBuffer final : public std::streambuf {
 public:
  explicit FileBuffer(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof(buffer_)); }

  // Writes what is buffered and closes the file; the errno of the first failure, or 0.
  int Close() {
    Drain();
    if (::close(fd_) != 0 && error_ == 0) error_ = errno;
    fd_ = -1;
    return error_;
  }
  ~FileBuffer() override {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  int_type overflow(int_type c) override {
    if (!Drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return Drain() ? 0 : -1; }

  // Writes the buffered bytes; false (and the buffer dropped) once any write failed.
  bool Drain() {
    for (const char* next = pbase(); next < pptr() && error_ == 0;) {
      const ssize_t written = ::write(fd_, next, static_cast<std::size_t>(pptr() - next));
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) error_ = written < 0 ? errno : EIO;
      if (written > 0) next += written;
    }
    setp(buffer_, buffer_ + sizeof(buffer_));
    return error_ == 0;
  }

  int fd_;
  int error_ = 0;
  char buffer_[1 << 16];
};

}  // namespace

PartialFile::PartialFile(std::string target_path)
    : target_(std::move(target_path)), path_(TemporaryPathFor(target_)), registration_(path_) {}

PartialFile::~PartialFile() {
  if (!committed_) std::remove(path_.c_str());
}

void PartialFile::Commit() {
  PCCBF_THROW_UNLESS(std::rename(path_.c_str(), target_.c_str()) == 0, kOutput,
                     target_ + ": cannot move the finished file into place (" + std::strerror(errno) + ")");
  committed_ = true;
}

struct AtomicFile::Impl {
  explicit Impl(std::string path) : partial(std::move(path)) {}
  PartialFile partial;
  std::unique_ptr<FileBuffer> buffer;
  std::ostream stream{nullptr};
};

AtomicFile::AtomicFile(std::string path) : impl_(std::make_unique<Impl>(std::move(path))) {
  const int fd = ::open(impl_->partial.path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  PCCBF_THROW_UNLESS(fd >= 0, kOutput,
                     impl_->partial.target() + ": cannot create the file (" + std::strerror(errno) + ")");
  impl_->buffer = std::make_unique<FileBuffer>(fd);
  impl_->stream.rdbuf(impl_->buffer.get());
}

AtomicFile::~AtomicFile() = default;

std::ostream& AtomicFile::stream() { return impl_->stream; }

const std::string& AtomicFile::path() const { return impl_->partial.target(); }

void AtomicFile::Commit() {
  const int error = impl_->buffer->Close();
  PCCBF_THROW_UNLESS(error == 0, kOutput, path() + ": cannot write the file (" + std::strerror(error) + ")");
  impl_->partial.Commit();
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  AtomicFile file(path);
  file.stream() << contents;
  file.Commit();
}

}  // namespace pccbf
