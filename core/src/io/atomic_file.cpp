#include "trajex/core/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <streambuf>

#include "trajex/core/error.h"

namespace trajex::core::io {

namespace {

namespace fs = std::filesystem;

// Temporary files being written, removed by the signal handler if the process is interrupted.
// The handler may only make async-signal-safe calls: it walks a fixed table of C strings.
constexpr std::size_t kSlots = 64;
std::array<std::atomic<const char*>, kSlots> pending{};
std::array<struct sigaction, 3> previous{};
constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};

extern "C" void removePendingAndReraise(int signal) {
  for (auto& slot : pending)
    if (const char* path = slot.load()) ::unlink(path);
  for (std::size_t i = 0; i < kSignals.size(); ++i)
    if (kSignals[i] == signal) ::sigaction(signal, &previous[i], nullptr);
  ::raise(signal);
}

// Installs the handler once, only for signals nobody else handles (the desktop application and
// tests may have their own).
void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (std::size_t i = 0; i < kSignals.size(); ++i) {
      struct sigaction current {};
      if (::sigaction(kSignals[i], nullptr, &current) != 0 || current.sa_handler != SIG_DFL)
        continue;
      previous[i] = current;
      struct sigaction action {};
      action.sa_handler = removePendingAndReraise;
      sigemptyset(&action.sa_mask);
      ::sigaction(kSignals[i], &action, nullptr);
    }
  });
}

int registerPending(const char* path) {
  for (std::size_t i = 0; i < kSlots; ++i) {
    const char* expected = nullptr;
    if (pending[i].compare_exchange_strong(expected, path)) return static_cast<int>(i);
  }
  return -1;  // more outputs in flight than slots: that one is not cleaned up on a signal
}

void unregisterPending(int slot) {
  if (slot >= 0) pending[static_cast<std::size_t>(slot)].store(nullptr);
}

// A stream buffer over a file descriptor (the exclusive temporary file is opened as one).
class FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd) : fd_(fd) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  bool failed() const { return failed_; }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n < static_cast<std::streamsize>(buffer_.size())) return std::streambuf::xsputn(s, n);
    // Large blocks go straight to the file.
    if (!drain() || !writeAll(s, static_cast<std::size_t>(n))) return 0;
    return n;
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    const bool ok = writeAll(pbase(), n);
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return ok;
  }
  bool writeAll(const char* data, std::size_t n) {
    while (n > 0 && !failed_) {
      const ssize_t w = ::write(fd_, data, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        failed_ = true;
        error_ = w < 0 ? errno : ENOSPC;
        break;
      }
      data += w;
      n -= static_cast<std::size_t>(w);
    }
    return !failed_;
  }

  int fd_;
  bool failed_ = false;
  int error_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

// Read once, the first time an output is written: umask can only be read by setting it.
mode_t processUmask() {
  static const mode_t mask = [] {
    const mode_t m = ::umask(0);
    ::umask(m);
    return m;
  }();
  return mask;
}

std::string reason(int error) {
  return error ? std::strerror(error) : "unknown error";
}

}  // namespace

struct AtomicFile::Impl {
  std::string path;
  std::string temp;  // empty when writing through a character device
  int fd = -1;
  int slot = -1;
  bool done = false;
  std::unique_ptr<FdBuffer> buffer;
  std::unique_ptr<std::ostream> out;

  void discard() {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (!temp.empty()) ::unlink(temp.c_str());
    unregisterPending(slot);
    slot = -1;
    done = true;
  }
};

AtomicFile::AtomicFile(std::string path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = std::move(path);
  struct stat st {
  }, followed{};
  if (::lstat(m.path.c_str(), &st) == 0) {
    // A link to a character device (/dev/stdout → /proc/self/fd/1 → /dev/pts/0) is written
    // through like the device; any other link is refused, never replaced.
    const bool linkToDevice =
        S_ISLNK(st.st_mode) && ::stat(m.path.c_str(), &followed) == 0 && S_ISCHR(followed.st_mode);
    if (S_ISCHR(st.st_mode) || linkToDevice) {
      m.fd = ::open(m.path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      if (m.fd < 0) throw InputError(m.path, 0, "cannot write to the device: " + reason(errno));
    } else if (!S_ISREG(st.st_mode)) {
      const char* what = S_ISDIR(st.st_mode)    ? "a folder"
                         : S_ISLNK(st.st_mode)  ? "a symbolic link"
                         : S_ISFIFO(st.st_mode) ? "a FIFO"
                         : S_ISSOCK(st.st_mode) ? "a socket"
                                                : "a special file";
      throw InputError(m.path, 0,
                       std::string("is ") + what + "; trajex replaces only regular files");
    }
  }
  if (m.fd < 0) {
    installHandlers();
    fs::path target(m.path);
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    // (append, not operator+: GCC 12 warns falsely on concatenated temporaries)
    std::string name(".");
    name.append(target.filename().string()).append(".trajex-XXXXXX");
    std::string pattern = (folder / name).string();
    // mkostemp creates the file with O_CREAT | O_EXCL and a random name; it never follows a link.
    m.fd = ::mkostemp(pattern.data(), O_CLOEXEC);
    if (m.fd < 0) throw InputError(m.path, 0, "cannot write the file: " + reason(errno));
    m.temp = pattern;
    // mkostemp makes the file private (0600); an output gets the usual 0666 less the umask.
    ::fchmod(m.fd, 0666 & ~processUmask());
    m.slot = registerPending(m.temp.c_str());
  }
  m.buffer = std::make_unique<FdBuffer>(m.fd);
  m.out = std::make_unique<std::ostream>(m.buffer.get());
}

AtomicFile::~AtomicFile() {
  if (!impl_->done) impl_->discard();
}

std::ostream& AtomicFile::stream() {
  return *impl_->out;
}

int AtomicFile::descriptor() const {
  return impl_->fd;
}

void AtomicFile::commit() {
  Impl& m = *impl_;
  m.out->flush();
  if (m.buffer->failed() || !*m.out) {
    const int error = m.buffer->error();
    m.discard();
    throw InputError(m.path, 0, "writing the file failed: " + reason(error));
  }
  if (m.temp.empty()) {  // a device: nothing to rename
    ::close(m.fd);
    m.fd = -1;
    m.done = true;
    return;
  }
  if (::fsync(m.fd) != 0) {
    const int error = errno;
    m.discard();
    throw InputError(m.path, 0, "writing the file failed: " + reason(error));
  }
  ::close(m.fd);
  m.fd = -1;
  // The destination may have become something else since the check; rename never follows a link
  // at the destination, and a folder there makes it fail.
  if (::rename(m.temp.c_str(), m.path.c_str()) != 0) {
    const int error = errno;
    m.discard();
    throw InputError(m.path, 0, "cannot replace the file: " + reason(error));
  }
  unregisterPending(m.slot);
  m.slot = -1;
  m.done = true;
  // The rename itself reaches the disk with the folder.
  const fs::path target(m.path);
  const std::string folder = target.has_parent_path() ? target.parent_path().string() : ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void writeFileAtomically(const std::string& path, std::string_view content) {
  AtomicFile file(path);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.commit();
}

}  // namespace trajex::core::io
