// Files that appear whole or not at all: written to a temporary name beside the target and renamed
// into place, so an interrupted run never leaves a half-written file that looks complete. Also the
// folders they go in.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace isoring::engine {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  void commit();  // flushes, closes and renames; throws std::runtime_error naming the file on failure

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

void write_file_atomically(const std::filesystem::path& target, const std::string& contents);

// Throws std::runtime_error when a part of `relative` below `dir` (a subfolder or the file itself) is a
// symbolic link: a link planted in a run folder must not send isoring's writes elsewhere.
void refuse_links_below(const std::filesystem::path& dir, const std::filesystem::path& relative);

// Creates `dir` (and its parents) unless it exists; throws std::runtime_error "cannot create the WHAT DIR".
void create_folder(const std::filesystem::path& dir, const std::string& what);

}  // namespace isoring::engine
