#include "engine/log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>

namespace isoring::engine {

Log::~Log() {
  if (fd_ >= 0) ::close(fd_);
}

void Log::open_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot write " + path.string() + ": " +
                             (errno == ELOOP
                                  ? std::string("it is a symbolic link, which isoring does not write through")
                                  : std::strerror(errno)));
  std::lock_guard lock(mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

void Log::line(const std::string& text) {
  if (parent_) return parent_->line(prefix_ + text);
  std::lock_guard lock(mutex_);
  if (to_stderr_) std::cerr << text << '\n';
  if (fd_ >= 0) {
    const std::string whole = text + '\n';
    for (size_t done = 0; done < whole.size();) {
      const ssize_t n = ::write(fd_, whole.data() + done, whole.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;  // a full disk: the log is best effort, the results files report their own failures
      done += static_cast<size_t>(n);
    }
  }
}

}  // namespace isoring::engine
