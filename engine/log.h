// The run log: lines to stderr (and to the run folder's run.log when there is one), one writer at a
// time because nodes log from several threads. The file is opened without following a symbolic link
// planted in its place, and appended to with O_APPEND, a whole line per write.
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <mutex>
#include <string>

namespace isoring::engine {

class Log {
 public:
  explicit Log(bool to_stderr = true) : to_stderr_(to_stderr) {}
  // A log whose lines go to `parent` with `prefix` in front: a sweep tags each node's lines with the
  // point they serve.
  Log(Log& parent, std::string prefix) : to_stderr_(false), parent_(&parent), prefix_(std::move(prefix)) {}
  ~Log();
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;
  // Throws std::runtime_error naming the file when it cannot be opened, or is a symbolic link.
  void open_file(const std::filesystem::path& path);
  void line(const std::string& text);

  template <class... Args>
  void info(fmt::format_string<Args...> f, Args&&... args) {
    line(fmt::format(f, std::forward<Args>(args)...));
  }

 private:
  std::mutex mutex_;
  bool to_stderr_;
  int fd_ = -1;
  Log* parent_ = nullptr;
  std::string prefix_;
};

}  // namespace isoring::engine
