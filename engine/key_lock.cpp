#include "engine/key_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace isoring::engine {

namespace {
std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown-host";
  return name;
}

std::string read_note(int fd) {
  char buffer[300];
  const ssize_t got = ::pread(fd, buffer, sizeof buffer - 1, 0);
  std::string text = got > 0 ? std::string(buffer, static_cast<size_t>(got)) : "";
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text.empty() ? "another process" : text;
}

// Whether `fd` is still the file at `path` (its holder removes the file before releasing the lock).
bool still_there(int fd, const std::filesystem::path& path) {
  struct stat open_file {
  }, named{};
  return ::fstat(fd, &open_file) == 0 && ::lstat(path.c_str(), &named) == 0 && open_file.st_dev == named.st_dev &&
         open_file.st_ino == named.st_ino;
}
}  // namespace

std::optional<KeyLock> KeyLock::acquire(const std::filesystem::path& path, const std::atomic<bool>* stop,
                                        const std::function<void(const std::string&)>& waiting) {
  bool said = false;
  while (true) {
    if (stop && stop->load()) return std::nullopt;
    // O_NOFOLLOW: a link planted as the lock file must not make isoring write the file it points to.
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      if (still_there(fd, path)) {
        const std::string note = host_name() + " " + std::to_string(::getpid()) + "\n";
        if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, note.data(), note.size(), 0) < 0) {
          // The lock holds without the note; only a waiter's message would be poorer.
        }
        return KeyLock(path, fd);
      }
      ::close(fd);  // won the lock of a file its holder had removed: take the new one
      continue;
    }
    const int error = errno;
    if (error != EWOULDBLOCK) {
      ::close(fd);
      throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(error));
    }
    if (!said && waiting) waiting(read_note(fd));
    said = true;
    ::close(fd);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

KeyLock::~KeyLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

}  // namespace isoring::engine
