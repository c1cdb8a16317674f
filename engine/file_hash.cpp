#include "engine/file_hash.h"

#include "engine/sha256.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <map>
#include <mutex>
#include <tuple>
#include <vector>

namespace isoring::engine {

namespace {

using Identity = std::tuple<std::string, dev_t, ino_t, off_t, long long>;

std::string hash_descriptor(int fd) {
  Sha256 h;
  std::vector<char> buffer(1 << 20);
  for (;;) {
    const ssize_t got = ::read(fd, buffer.data(), buffer.size());
    if (got < 0) return "";
    if (got == 0) break;
    h.update(buffer.data(), static_cast<std::size_t>(got));
  }
  return h.hex();
}

}  // namespace

std::string file_content_hash(const std::string& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return "";
  const Identity id{path, st.st_dev, st.st_ino, st.st_size,
                    static_cast<long long>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec};
  static std::mutex mutex;
  static std::map<Identity, std::string> known;
  {
    std::lock_guard lock(mutex);
    if (auto it = known.find(id); it != known.end()) return it->second;
  }
  // O_NONBLOCK: should the path have become a FIFO since the stat, the open does not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return "";
  struct stat opened {};
  std::string digest;
  if (::fstat(fd, &opened) == 0 && S_ISREG(opened.st_mode)) digest = hash_descriptor(fd);
  ::close(fd);
  if (digest.empty()) return "";
  std::lock_guard lock(mutex);
  known[id] = digest;
  return digest;
}

}  // namespace isoring::engine
