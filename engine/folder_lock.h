// One writer per run or sweep folder: an exclusive flock on FOLDER/.lock, held for the life of the
// object (the kernel drops it when the process ends, however it ends). The holder's pid and command
// are written into the file, so a second `isoring run`, `sweep` or `--resume` into the same folder is
// refused at once with a message naming the process, instead of interleaving its logs and results.
#pragma once

#include <filesystem>
#include <string>

namespace isoring::engine {

class FolderLock {
 public:
  // Throws std::runtime_error "FOLDER is in use by process PID (COMMAND)" when another process holds it.
  FolderLock(const std::filesystem::path& dir, const std::string& command_line);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace isoring::engine
