#include "engine/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace isoring::engine {

namespace {
std::string read_holder(int fd) {
  char buffer[512];
  const ssize_t got = ::pread(fd, buffer, sizeof buffer - 1, 0);
  if (got <= 0) return "";
  std::string text(buffer, static_cast<size_t>(got));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text;
}
}  // namespace

FolderLock::FolderLock(const std::filesystem::path& dir, const std::string& command_line) {
  const auto path = dir / ".lock";
  // O_NOFOLLOW: a link planted as .lock must not make isoring truncate the file it points to.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot lock " + dir.string() + ": " + path.string() + ": " + std::strerror(errno) +
                             (errno == ELOOP ? " (a symbolic link)" : ""));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = read_holder(fd_);
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK)
      throw std::runtime_error(dir.string() + " is in use by " +
                               (holder.empty() ? std::string("another process") : "process " + holder) +
                               "; wait for it to finish, or give another --out");
    throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(error));
  }
  const std::string text = std::to_string(::getpid()) + " (" + command_line.substr(0, 300) + ")\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) < 0) {
    // The lock holds without the note; only the refusal's message would be poorer.
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays, naming the last holder
}

}  // namespace isoring::engine
