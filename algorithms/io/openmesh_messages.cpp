#include "algorithms/io/openmesh_messages.h"

#include <OpenMesh/Core/System/omstream.hh>

#include <iostream>
#include <mutex>
#include <sstream>
#include <streambuf>
#include <utility>

namespace isoring::mesh_io {

namespace {

// OpenMesh writes from whichever thread reads or decimates; one lock covers the collected text. No put
// area: every character arrives through overflow or xsputn, which never call each other here.
class Sink : public std::streambuf {
 public:
  std::string take() {
    std::lock_guard lock(mutex_);
    return std::exchange(text_, std::string());
  }

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    std::lock_guard lock(mutex_);
    if (text_.size() < kMostBytes) text_.append(s, static_cast<size_t>(n));
    return n;
  }
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    xsputn(&ch, 1);
    return c;
  }

 private:
  static constexpr size_t kMostBytes = 1 << 16;  // a reader complaining once per line of a huge file
  std::mutex mutex_;
  std::string text_;
};

// Never destroyed: OpenMesh's streams (function statics in its library) may outlive any static here.
Sink& sink() {
  static Sink* buffer = new Sink;
  return *buffer;
}

}  // namespace

void start_collecting_openmesh_messages() {
  static std::once_flag once;
  std::call_once(once, [] {
    // The streams' own buffer is replaced rather than their targets rewired: disconnecting OpenMesh's
    // std::cerr target leaks the wrapper it allocated for it, which the sanitizers report at exit.
    Sink& collected = sink();
    omerr().rdbuf(&collected);
    omout().rdbuf(&collected);
    omlog().rdbuf(&collected);
  });
  sink().take();
}

std::vector<std::string> take_openmesh_messages() {
  std::vector<std::string> lines;
  std::istringstream in(sink().take());
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    line.erase(0, line.find_first_not_of(" \t"));
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

}  // namespace isoring::mesh_io
