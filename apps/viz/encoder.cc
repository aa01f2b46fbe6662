#include "apps/viz/encoder.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "util/interrupt.h"

extern char** environ;

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw EncodeError(path.string() + ": " + what);
}

// A file that is deleted when it goes out of scope unless released.
class TempFile {
 public:
  explicit TempFile(fs::path path) : path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    std::error_code ec;
    if (!path_.empty()) fs::remove(path_, ec);
  }
  const fs::path& path() const { return path_; }
  // Renames the file over `target`; afterwards there is nothing left to delete.
  void rename_to(const fs::path& target) {
    if (::rename(path_.c_str(), target.c_str()) != 0) {
      fail(target, std::string("cannot rename into place: ") + std::strerror(errno));
    }
    path_.clear();
  }

 private:
  fs::path path_;
};

fs::path temp_beside(const fs::path& target, const std::string& tag) {
  return target.string() + "." + tag + ".tmp." + std::to_string(::getpid());
}

std::string fps_text(double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", fps);
  return buf;
}

// SIGPIPE ignored while we write to ffmpeg, so that its early death is an EPIPE we can
// report rather than a signal that kills this process.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() { previous_ = std::signal(SIGPIPE, SIG_IGN); }
  ~IgnoreSigpipe() { std::signal(SIGPIPE, previous_); }

 private:
  void (*previous_)(int) = nullptr;
};

// One run of the ffmpeg program with raw frames on its stdin and its stderr in a log file.
class Ffmpeg {
 public:
  Ffmpeg(const fs::path& target, const std::vector<std::string>& args)
      : target_(target),
        log_(fs::temp_directory_path() / ("gaitlab_ffmpeg." + std::to_string(::getpid()) + "." +
                                          std::to_string(counter_++) + ".log")) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) fail(target_, std::string("pipe: ") + std::strerror(errno));
    const int log_fd = ::open(log_.path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (log_fd < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      fail(target_,
           "cannot create ffmpeg's log " + log_.path().string() + ": " + std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, log_fd, 2);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t defaults;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGPIPE);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);

    std::vector<std::string> argv = {"ffmpeg", "-hide_banner", "-nostats", "-loglevel", "error"};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (std::string& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    const int err = posix_spawnp(&pid_, "ffmpeg", &actions, &attr, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(fds[0]);
    ::close(log_fd);
    if (err != 0) {
      ::close(fds[1]);
      pid_ = -1;
      fail(target_,
           std::string("cannot run ffmpeg (install the ffmpeg package): ") + std::strerror(err));
    }
    stdin_ = fds[1];
  }

  Ffmpeg(const Ffmpeg&) = delete;
  Ffmpeg& operator=(const Ffmpeg&) = delete;

  // An abandoned run (an exception on the way) is stopped, not left to finish a file.
  ~Ffmpeg() {
    if (stdin_ >= 0) ::close(stdin_);
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }

  void write(const unsigned char* data, std::size_t size) {
    while (size > 0) {
      const ssize_t n = ::write(stdin_, data, size);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int err = errno;
        if (err == EPIPE) finish();  // ffmpeg gave up: report why
        fail(target_, std::string("writing frames to ffmpeg: ") + std::strerror(err));
      }
      data += n;
      size -= static_cast<std::size_t>(n);
    }
  }

  void write_frame(cairo_surface_t* surface) {
    cairo_surface_flush(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const int width = cairo_image_surface_get_width(surface);
    const int height = cairo_image_surface_get_height(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const std::size_t row = static_cast<std::size_t>(width) * 4;
    if (static_cast<std::size_t>(stride) == row) {
      write(data, row * height);
    } else {
      for (int y = 0; y < height; ++y) write(data + static_cast<std::size_t>(y) * stride, row);
    }
  }

  // Closes ffmpeg's input and waits for it; throws with its complaint if it failed.
  void finish() {
    if (stdin_ >= 0) ::close(stdin_);
    stdin_ = -1;
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0) {
      if (errno != EINTR) fail(target_, std::string("waiting for ffmpeg: ") + std::strerror(errno));
    }
    pid_ = -1;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
    std::string why = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                        : "killed by signal " + std::to_string(WTERMSIG(status));
    const std::string complaint = last_log_line();
    fail(target_, "ffmpeg failed (" + why + ")" + (complaint.empty() ? "" : ": " + complaint));
  }

 private:
  std::string last_log_line() const {
    std::ifstream in(log_.path());
    std::string line, last;
    while (std::getline(in, line)) {
      if (!line.empty()) last = line;
    }
    return last;
  }

  static inline int counter_ = 0;
  fs::path target_;
  TempFile log_;
  pid_t pid_ = -1;
  int stdin_ = -1;
};

std::vector<std::string> raw_input(const VideoSpec& spec, double fps) {
  return {"-f",    "rawvideo",    "-pix_fmt",
          "bgra",  "-s",          std::to_string(spec.width) + "x" + std::to_string(spec.height),
          "-r",    fps_text(fps), "-i",
          "pipe:0"};
}

class Canvas {
 public:
  Canvas(int width, int height)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height)) {}
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  ~Canvas() { cairo_surface_destroy(surface_); }
  cairo_surface_t* get() const { return surface_; }
  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  // An opaque black picture, so that whatever DrawFrame leaves unpainted is not transparent.
  void clear() {
    cairo_t* cr = cairo_create(surface_);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_paint(cr);
    cairo_destroy(cr);
  }

 private:
  cairo_surface_t* surface_;
};

}  // namespace

void encode_video(const fs::path& path, const VideoSpec& spec, const DrawFrame& draw) {
  if (spec.width <= 0 || spec.height <= 0 || spec.frames <= 0 || !(spec.fps > 0.0)) {
    fail(path, "nothing to encode (" + std::to_string(spec.width) + "x" +
                   std::to_string(spec.height) + ", " + std::to_string(spec.frames) + " frames)");
  }
  if (spec.format == VideoFormat::kMp4 && (spec.width % 2 != 0 || spec.height % 2 != 0)) {
    fail(path, "an MP4 (H.264, yuv420p) needs an even width and height, not " +
                   std::to_string(spec.width) + "x" + std::to_string(spec.height));
  }
  Canvas canvas(spec.width, spec.height);
  if (!canvas.ok())
    fail(path, "cannot make a " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                   " image");
  const IgnoreSigpipe ignore_sigpipe;
  TempFile out(temp_beside(path, "video"));

  auto feed = [&](Ffmpeg& ffmpeg, int index) {
    throw_if_interrupted();  // the temporary files go as the stack unwinds
    canvas.clear();
    draw(index, canvas.get());
    ffmpeg.write_frame(canvas.get());
  };

  if (spec.format == VideoFormat::kMp4) {
    std::vector<std::string> args = raw_input(spec, spec.fps);
    for (const char* a : {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt",
                          "yuv420p", "-movflags", "+faststart", "-f", "mp4", "-y"}) {
      args.push_back(a);
    }
    args.push_back(out.path().string());
    Ffmpeg ffmpeg(path, args);
    for (int i = 0; i < spec.frames; ++i) feed(ffmpeg, i);
    ffmpeg.finish();
  } else {
    // Pass 1: a palette from a sample of the frames (the colours of a scene do not change much;
    // a sample keeps this pass cheap). Pass 2: every frame, mapped onto that palette.
    TempFile palette(temp_beside(path, "palette") += ".png");
    {
      std::vector<std::string> args = raw_input(spec, 1.0);
      for (const char* a :
           {"-vf", "palettegen=max_colors=256:reserve_transparent=0:stats_mode=full", "-frames:v",
            "1", "-f", "image2", "-c:v", "png", "-y"}) {
        args.push_back(a);
      }
      args.push_back(palette.path().string());
      Ffmpeg ffmpeg(path, args);
      const int samples = std::min(spec.frames, 24);
      for (int k = 0; k < samples; ++k) {
        feed(ffmpeg,
             samples == 1
                 ? 0
                 : static_cast<int>(std::lround(double(k) * (spec.frames - 1) / (samples - 1))));
      }
      ffmpeg.finish();
    }
    std::vector<std::string> args = raw_input(spec, spec.fps);
    for (const char* a : {"-i"}) args.push_back(a);
    args.push_back(palette.path().string());
    for (const char* a : {"-lavfi", "[0:v][1:v]paletteuse=dither=bayer:bayer_scale=4", "-loop", "0",
                          "-f", "gif", "-y"}) {
      args.push_back(a);
    }
    args.push_back(out.path().string());
    Ffmpeg ffmpeg(path, args);
    for (int i = 0; i < spec.frames; ++i) feed(ffmpeg, i);
    ffmpeg.finish();
  }
  out.rename_to(path);
}

void write_png(const fs::path& path, cairo_surface_t* surface) {
  TempFile out(temp_beside(path, "image"));
  const cairo_status_t status = cairo_surface_write_to_png(surface, out.path().c_str());
  if (status != CAIRO_STATUS_SUCCESS) {
    fail(path, std::string("cannot write the PNG: ") + cairo_status_to_string(status));
  }
  out.rename_to(path);
}

}  // namespace gaitlab
