#include "engine/disk_cache.h"

#include "engine/json_dump.h"

#include "engine/atomic_file.h"
#include "engine/sha256.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string_view>

namespace isoring::engine {

namespace {
// The first line of an entry; a different format, type, version or key is a miss. The second line is
// "sha256 DIGEST BYTES" of everything after it (the metrics line and the body), so a flipped bit or a
// body spliced in from another entry is caught before any of it is used.
std::string header(const GraphNode& node, const std::string& key) {
  return fmt::format("isoring-cache 2 {} {} {}", node.type->name, node.type->version, key);
}

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read it");
  return text.str();
}

// The payload (metrics line and body) of `text` once its header and checksum are right; throws saying
// what is wrong.
std::string_view verified_payload(const std::string& text, const std::string& expected_header) {
  if (text.empty()) throw std::runtime_error("the file is empty (a write cut short, or truncated)");
  const size_t first = text.find('\n');
  if (first == std::string::npos) throw std::runtime_error("the file is truncated: it ends inside its header");
  const std::string_view head(text.data(), first);
  if (head != expected_header) {
    if (head.rfind("isoring-cache ", 0) != 0) throw std::runtime_error("not an isoring cache entry");
    if (head.rfind("isoring-cache 2 ", 0) != 0) throw std::runtime_error("written by another isoring version");
    throw std::runtime_error("written for another node or version");
  }
  const size_t second = text.find('\n', first + 1);
  if (second == std::string::npos) throw std::runtime_error("the file is truncated: it ends before its checksum");
  std::istringstream line(text.substr(first + 1, second - first - 1));
  std::string word, digest;
  unsigned long long bytes = 0;
  if (!(line >> word >> digest >> bytes) || word != "sha256") throw std::runtime_error("its checksum line is garbled");
  const std::string_view payload(text.data() + second + 1, text.size() - second - 1);
  if (payload.size() != bytes)
    throw std::runtime_error(fmt::format("the file is truncated or extended: {} bytes after the checksum, {} written",
                                         payload.size(), bytes));
  if (sha256_hex(payload) != digest) throw std::runtime_error("its checksum does not match: the entry is corrupt");
  return payload;
}
}  // namespace

DiskCache::DiskCache(std::filesystem::path dir, std::uintmax_t max_bytes, bool keep_all)
    : dir_(std::move(dir)), max_bytes_(max_bytes), keep_all_(keep_all) {
  create_folder(dir_, "cache folder");
}

bool DiskCache::keeps(const GraphNode& node) const {
  return node.type->persistence && (node.type->persistence->by_default || keep_all_);
}

namespace {
// An entry's file: the 32 hex digits of a node key and ".bin"; anything else in the folder is not ours.
bool is_entry(const std::filesystem::directory_entry& f) {
  const std::string name = f.path().filename().string();
  if (name.size() != 36 || name.substr(32) != ".bin") return false;
  std::error_code ec;
  return f.is_regular_file(ec) && name.find_first_not_of("0123456789abcdef") == 32;
}
}  // namespace

DiskCache::Usage DiskCache::usage() const {
  Usage u;
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(dir_, ec))
    if (is_entry(f)) ++u.entries, u.bytes += f.file_size(ec);
  return u;
}

int DiskCache::prune(std::uintmax_t max_bytes) const {
  struct Entry {
    std::filesystem::file_time_type used;
    std::uintmax_t bytes;
    std::filesystem::path path;
  };
  std::vector<Entry> entries;
  std::uintmax_t total = 0;
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(dir_, ec))
    if (is_entry(f)) {
      entries.push_back({f.last_write_time(ec), f.file_size(ec), f.path()});
      total += entries.back().bytes;
    }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.used < b.used; });
  int removed = 0;
  for (const auto& e : entries) {
    if (total <= max_bytes) break;
    // Another process may have removed it first: either way it is gone.
    std::filesystem::remove(e.path, ec);
    total -= std::min(total, e.bytes);
    ++removed;
  }
  return removed;
}

std::optional<NodeOutcome> DiskCache::load(const GraphNode& node, const std::string& key,
                                           const std::vector<Value>& inputs, Log& log) const {
  if (!keeps(node)) return std::nullopt;
  const auto path = path_of(key);
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(path, ec))) return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  try {
    if (!std::filesystem::is_regular_file(std::filesystem::symlink_status(path, ec)))
      throw std::runtime_error("not a regular file");
    const std::string text = read_all(path);
    std::istringstream in{std::string(verified_payload(text, header(node, key)))};
    std::string metrics;
    std::getline(in, metrics);
    NodeOutcome outcome;
    outcome.metrics = nlohmann::json::parse(metrics);
    outcome.outputs = node.type->persistence->load(in, inputs, node.params);
    if (outcome.outputs.size() != node.type->outputs.size()) throw std::runtime_error("wrong number of outputs");
    outcome.ok = true;
    outcome.reused = "disk";
    std::filesystem::last_write_time(path, std::filesystem::file_time_type::clock::now(), ec);  // recently used
    outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return outcome;
  } catch (const std::exception& e) {
    log.line(fmt::format("[{}] warning: ignoring cache entry {} and computing it again: {}", node.id, path.string(),
                         e.what()));
    return std::nullopt;
  }
}

void DiskCache::save(const GraphNode& node, const std::string& key, const NodeOutcome& outcome, Log& log) const {
  if (!keeps(node) || !outcome.ok) return;
  try {
    std::ostringstream payload;
    payload << dump_json(outcome.metrics) << "\n";
    node.type->persistence->save(outcome.outputs, payload);
    const std::string body = std::move(payload).str();
    AtomicFile file(path_of(key));
    file.stream() << header(node, key) << "\n"
                  << "sha256 " << sha256_hex(body) << " " << body.size() << "\n"
                  << body;
    file.commit();
    if (max_bytes_ > 0) prune(max_bytes_);
  } catch (const std::exception& e) {
    log.line(fmt::format("[{}] warning: cannot keep it in the cache: {}", node.id, e.what()));
  }
}

}  // namespace isoring::engine
