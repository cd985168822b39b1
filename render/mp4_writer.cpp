#include "render/mp4_writer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>
#include <vector>

#include "common/error.hpp"
#include "common/atomic_file.hpp"

extern char** environ;

namespace pccbf::render {
namespace {

// Writes all of `data` to `fd` with SIGPIPE blocked in this thread, so that a dead reader
// gives EPIPE instead of ending the process; a SIGPIPE raised meanwhile is consumed. Returns
// 0 or the errno of the failed write.
int WriteAll(int fd, const std::uint8_t* data, std::size_t size) {
  sigset_t pipe_set;
  sigset_t old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  int error = 0;
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  if (error == EPIPE) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  return error;
}

// The last non-empty line ffmpeg wrote to its log, or "no message".
std::string LastLine(std::FILE* log) {
  std::fflush(log);
  std::rewind(log);
  std::string text;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), log)) > 0) text.append(buffer, n);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const std::size_t start = text.find_last_of('\n');
  const std::string line = start == std::string::npos ? text : text.substr(start + 1);
  return line.empty() ? "no message" : line;
}

}  // namespace

struct Mp4Writer::Impl {
  std::string path;
  std::optional<PartialFile> partial;  // What ffmpeg writes, renamed onto `path` by Finish().
  Mp4WriterOptions options;
  pid_t child = -1;
  int pipe_fd = -1;
  std::FILE* log = nullptr;
  std::int64_t num_frames = 0;
  bool finished = false;

  // Closes the pipe and reaps ffmpeg; returns its wait status.
  int CloseAndWait() {
    if (pipe_fd >= 0) ::close(pipe_fd);
    pipe_fd = -1;
    int status = 0;
    if (child > 0) {
      while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
    }
    child = -1;
    return status;
  }

  std::string FfmpegFailure(int status) const {
    std::string how;
    if (WIFEXITED(status)) {
      how = "exit status " + std::to_string(WEXITSTATUS(status));
    } else if (WIFSIGNALED(status)) {
      how = "killed by signal " + std::to_string(WTERMSIG(status));
    } else {
      how = "ended";
    }
    return "video " + path + ": ffmpeg failed (" + how + "): " + LastLine(log);
  }

  ~Impl() {
    if (child > 0) {
      ::kill(child, SIGTERM);
      CloseAndWait();
    }
    if (log != nullptr) std::fclose(log);
  }
};

Mp4Writer::Mp4Writer(std::string path, Mp4WriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  const Mp4WriterOptions& o = options;
  PCCBF_THROW_UNLESS(o.width_px >= 2 && o.height_px >= 2 && o.width_px % 2 == 0 &&
                         o.height_px % 2 == 0,
                     kConfig,
                     "video " + path + ": frame size " + std::to_string(o.width_px) + "x" +
                         std::to_string(o.height_px) +
                         " px must be even on both sides (H.264 yuv420p)");
  PCCBF_THROW_UNLESS(o.rate_hz > 0.0 && o.rate_hz <= 240.0, kConfig,
                     "video " + path + ": frame rate " + std::to_string(o.rate_hz) +
                         " Hz is outside (0, 240]");
  PCCBF_THROW_UNLESS(o.crf >= 0 && o.crf <= 51, kConfig,
                     "video " + path + ": crf " + std::to_string(o.crf) + " is outside [0, 51]");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::error_code error;
  PCCBF_THROW_UNLESS(folder.empty() || std::filesystem::is_directory(folder, error), kInput,
                     "video " + path + ": the folder " + folder.string() + " does not exist");
  Impl& impl = *impl_;
  impl.path = std::move(path);
  impl.options = std::move(options);
  impl.partial.emplace(impl.path);
  impl.log = std::tmpfile();
  PCCBF_THROW_UNLESS(impl.log != nullptr, kInput,
                     "video " + impl.path + ": cannot create a log file for ffmpeg: " +
                         std::strerror(errno));

  int fds[2];
  PCCBF_THROW_UNLESS(::pipe2(fds, O_CLOEXEC) == 0, kInput,
                     "video " + impl.path + ": cannot create a pipe: " + std::strerror(errno));
  char size[32];
  std::snprintf(size, sizeof(size), "%dx%d", impl.options.width_px, impl.options.height_px);
  char rate[32];
  std::snprintf(rate, sizeof(rate), "%.9g", impl.options.rate_hz);
  const std::string crf = std::to_string(impl.options.crf);
  const std::vector<std::string> args = {
      impl.options.ffmpeg, "-nostats", "-hide_banner", "-loglevel", "error", "-y",
      "-f", "rawvideo", "-pix_fmt", "bgr24", "-video_size", size, "-framerate", rate,
      "-i", "pipe:0", "-an", "-c:v", "libx264", "-preset", "veryfast", "-crf", crf,
      "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", impl.partial->path()};
  std::vector<char*> argv;
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fileno(impl.log), STDERR_FILENO);
  pid_t child = -1;
  const int spawned = posix_spawnp(&child, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (spawned != 0) {
    ::close(fds[1]);
    ThrowInputError("video " + impl.path + ": cannot start '" + impl.options.ffmpeg + "' (" +
                    std::strerror(spawned) + "); install the Debian package ffmpeg");
  }
  impl.child = child;
  impl.pipe_fd = fds[1];
}

Mp4Writer::~Mp4Writer() = default;
Mp4Writer::Mp4Writer(Mp4Writer&&) noexcept = default;
Mp4Writer& Mp4Writer::operator=(Mp4Writer&&) noexcept = default;

std::int64_t Mp4Writer::num_frames() const { return impl_->num_frames; }
const std::string& Mp4Writer::path() const { return impl_->path; }

void Mp4Writer::Write(const ColorFrame& frame) {
  Impl& impl = *impl_;
  PCCBF_THROW_UNLESS(!impl.finished && impl.pipe_fd >= 0, kInput,
                     "video " + impl.path + ": a frame was written after Finish()");
  const std::size_t bytes =
      static_cast<std::size_t>(impl.options.width_px) * impl.options.height_px * 3;
  PCCBF_THROW_UNLESS(frame.width_px == impl.options.width_px &&
                         frame.height_px == impl.options.height_px && frame.bgr.size() == bytes,
                     kInput,
                     "video " + impl.path + ": frame " + std::to_string(impl.num_frames) + " is " +
                         std::to_string(frame.width_px) + "x" + std::to_string(frame.height_px) +
                         " px with " + std::to_string(frame.bgr.size()) + " bytes; the video is " +
                         std::to_string(impl.options.width_px) + "x" +
                         std::to_string(impl.options.height_px) + " BGR8");
  const int error = WriteAll(impl.pipe_fd, frame.bgr.data(), bytes);
  if (error != 0) {
    const int status = impl.CloseAndWait();
    throw Error(ErrorKind::kOutput, impl.FfmpegFailure(status) + " (while writing frame " +
                    std::to_string(impl.num_frames) + ": " + std::strerror(error) + ")");
  }
  ++impl.num_frames;
}

void Mp4Writer::Finish() {
  Impl& impl = *impl_;
  PCCBF_THROW_UNLESS(!impl.finished, kInput, "video " + impl.path + ": Finish() called twice");
  PCCBF_THROW_UNLESS(impl.num_frames > 0, kInput,
                     "video " + impl.path + ": no frames were written");
  const int status = impl.CloseAndWait();
  // ffmpeg reads only our frames, so its failure is one of writing the video (a full disk).
  PCCBF_THROW_UNLESS(WIFEXITED(status) && WEXITSTATUS(status) == 0, kOutput,
                     impl.FfmpegFailure(status));
  impl.partial->Commit();
  impl.finished = true;
}

}  // namespace pccbf::render
