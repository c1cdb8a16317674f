#include "engine/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace isoring::engine {

namespace {
// The host too: processes on two hosts sharing a folder (the ranks of an MPI sweep writing one cache
// entry) may have the same pid.
std::string host_name() {
  char name[256] = {};
  return ::gethostname(name, sizeof name - 1) == 0 ? name : "host";
}

std::filesystem::path temporary_name(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  static const std::string host = host_name();
  // Built by appending: GCC 12 warns (-Wrestrict, falsely) on `"." + std::string&&`.
  std::string name = ".";
  name += target.filename().string();
  name += ".part-" + host + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return target.parent_path() / name;
}

// The temporary file is created here, exclusively and not through a link, before the stream opens it:
// a link planted under the temporary name cannot redirect the write.
std::filesystem::path create_temporary(const std::filesystem::path& target) {
  const std::filesystem::path temporary = temporary_name(target);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + target.string() + ": " + std::strerror(errno));
  ::close(fd);
  return temporary;
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temporary_(create_temporary(target_)), out_(temporary_, std::ios::binary) {
  if (!out_) throw std::runtime_error("cannot write " + target_.string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temporary_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error("cannot write " + target_.string() + " (disk full?)");
  std::error_code ec;
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) throw std::runtime_error("cannot write " + target_.string() + ": " + ec.message());
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& target, const std::string& contents) {
  AtomicFile file(target);
  file.stream() << contents;
  file.commit();
}

void refuse_links_below(const std::filesystem::path& dir, const std::filesystem::path& relative) {
  std::filesystem::path at = dir;
  for (const auto& part : relative) {
    at /= part;
    std::error_code ec;
    if (std::filesystem::is_symlink(std::filesystem::symlink_status(at, ec)))
      throw std::runtime_error(at.string() +
                               " is a symbolic link; isoring does not write through links in a run folder");
  }
}

void create_folder(const std::filesystem::path& dir, const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error("cannot create the " + what + " " + dir.string() + (ec ? ": " + ec.message() : ""));
}

}  // namespace isoring::engine
