#include "engine/log.h"

#include <iostream>

namespace isoring::engine {

void Log::open_file(const std::filesystem::path& path) {
  std::lock_guard lock(mutex_);
  file_.open(path, std::ios::app);
}

void Log::line(const std::string& text) {
  std::lock_guard lock(mutex_);
  if (to_stderr_) std::cerr << text << '\n';
  if (file_) file_ << text << '\n' << std::flush;
}

}  // namespace isoring::engine
