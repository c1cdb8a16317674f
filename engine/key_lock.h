// One computation of a cache entry at a time, across the processes (and hosts) that share a cache
// folder: an exclusive flock on the entry's KEY.lock beside it. The kernel drops the lock when its
// holder ends, however it ends, so a lock file left by a killed process holds nobody up (no stale lock
// to break); over NFS, Linux takes the flock as a whole-file lock on the server, which drops it when the
// holder's host stops renewing its lease. The holder removes the file before releasing it, and a waiter
// that won the lock of a file since removed takes the new one, so two holders never meet.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>

namespace isoring::engine {

class KeyLock {
 public:
  // Holds the lock on `path`, waiting (polling every 20 ms) while another process holds it; `waiting`
  // is called once, with the holder's note ("host pid"), when it has to wait. Nothing when `stop` is
  // raised first. Throws std::runtime_error naming the file when it cannot be opened (a read-only
  // folder): the caller then computes without it.
  static std::optional<KeyLock> acquire(const std::filesystem::path& path, const std::atomic<bool>* stop,
                                        const std::function<void(const std::string& holder)>& waiting = {});
  KeyLock(KeyLock&& other) noexcept : path_(std::move(other.path_)), fd_(other.fd_) { other.fd_ = -1; }
  KeyLock& operator=(KeyLock&& other) noexcept {
    std::swap(path_, other.path_);
    std::swap(fd_, other.fd_);
    return *this;
  }
  KeyLock(const KeyLock&) = delete;
  ~KeyLock();  // removes the file, then releases the lock

 private:
  KeyLock(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace isoring::engine
