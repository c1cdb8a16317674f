#include "algorithms/io/off_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string_view>
#include <vector>

namespace isoring::mesh_io {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// The words of a line, into `out` (cleared first).
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  for (size_t i = 0; i < line.size();) {
    while (i < line.size() && is_space(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
}

struct Line {
  long long number = 0;   // 1-based, in the file
  std::string_view text;  // without the comment
};

// Every line with content: '#' comments dropped, blank lines skipped. Words are split when a line is
// read, so a mesh of millions of lines costs a few words of memory per line here.
std::vector<Line> content_lines(const std::string& text) {
  std::vector<Line> lines;
  long long number = 0;
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++number;
    std::string_view line(text.data() + start, end - start);
    if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    if (std::any_of(line.begin(), line.end(), [](char c) { return !is_space(c); })) lines.push_back({number, line});
    start = end + 1;
  }
  return lines;
}

bool parse_double(std::string_view word, double& value) {
  const std::string s(word);
  char* end = nullptr;
  value = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

bool parse_index(std::string_view word, long long& value) {
  const std::string s(word);
  if (s.empty() || s.size() > 19 || s.find_first_not_of("-0123456789") != std::string::npos) return false;
  char* end = nullptr;
  value = std::strtoll(s.c_str(), &end, 10);
  return end == s.c_str() + s.size();
}

std::optional<OffKeyword> keyword_of(std::string_view word) {
  OffKeyword k;
  auto take = [&word](std::string_view prefix) {
    if (word.substr(0, prefix.size()) != prefix) return false;
    word.remove_prefix(prefix.size());
    return true;
  };
  k.texcoords = take("ST");
  k.colours = take("C");
  k.normals = take("N");
  k.homogeneous = take("4");
  k.dimension_line = take("n");
  if (word != "OFF") return std::nullopt;
  return k;
}

std::string name_of(const OffKeyword& k) {
  return fmt::format("{}{}{}{}{}OFF", k.texcoords ? "ST" : "", k.colours ? "C" : "", k.normals ? "N" : "",
                     k.homogeneous ? "4" : "", k.dimension_line ? "n" : "");
}

}  // namespace

OffKeyword read_off_keyword(const std::string& path, const std::string& text) {
  // Only the first line with content is needed; a bounded prefix keeps a huge file from being split.
  const std::string prefix = text.substr(0, std::min<size_t>(text.size(), 1 << 16));
  const auto lines = content_lines(prefix);
  std::vector<std::string_view> words;
  if (!lines.empty()) split(lines[0].text, words);
  const auto k = words.empty() ? std::nullopt : keyword_of(words[0]);
  if (!k)
    throw MeshError(
        path,
        fmt::format("not an OFF file: the first line is \"{}\", expected \"OFF\" or a variant "
                    "(NOFF, COFF, CNOFF, STOFF, 4OFF, nOFF, ...)",
                    printable(std::string(lines.empty() ? prefix.substr(0, prefix.find('\n')) : lines[0].text), 40)));
  OffKeyword out = *k;
  out.binary = words.size() > 1 && words[1] == "BINARY";
  return out;
}

RawMesh read_ascii_off(const std::string& path, const std::string& text, long long max_elements) {
  const OffKeyword k = read_off_keyword(path, text);
  const std::string name = name_of(k);
  const std::vector<Line> lines = content_lines(text);
  auto at = [&path](const Line& l, const std::string& why) {
    return MeshError(path, fmt::format("line {}: {}", l.number, why));
  };

  // The header's numbers: [dimension] VERTICES FACES [EDGES], from the keyword's line on.
  std::vector<std::string_view> words, header;
  split(lines[0].text, header);
  header.erase(header.begin());
  const size_t needed = (k.dimension_line ? 1 : 0) + 2;
  size_t next = 1;
  while (header.size() < needed && next < lines.size()) {
    split(lines[next].text, words);
    header.insert(header.end(), words.begin(), words.end());
    ++next;
  }
  const Line& counts_line = lines[next - 1];
  if (header.size() < needed)
    throw MeshError(path, "the OFF header has no vertex and face counts (the file ends early)");
  if (header.size() > needed + 1) throw at(counts_line, "the OFF counts line should be \"VERTICES FACES EDGES\"");
  if (k.dimension_line) {
    long long d = 0;
    if (!parse_index(header[0], d) || d < 1)
      throw at(counts_line,
               fmt::format("{} needs a dimension, got \"{}\"", name, printable(std::string(header[0]), 20)));
    if (d != 3)
      throw at(counts_line,
               fmt::format("a {}-dimensional {} file is not a surface in 3D space; only dimension 3 is read", d, name));
    header.erase(header.begin());
  }
  double nv = 0, nf = 0;
  if (!parse_double(header[0], nv) || !parse_double(header[1], nf))
    throw at(counts_line, "the OFF counts line should be \"VERTICES FACES EDGES\"");
  if (nv < 0 || nf < 0 || nv != std::floor(nv) || nf != std::floor(nf))
    throw MeshError(path,
                    fmt::format("the OFF header's counts ({} vertices, {} faces) are not whole non-negative numbers",
                                printable(std::string(header[0]), 20), printable(std::string(header[1]), 20)));
  // Clamped before the conversion (a count beyond long long is undefined behaviour, found by fuzzing).
  const long long vertices = static_cast<long long>(std::min(nv, 1e15)),
                  faces = static_cast<long long>(std::min(nf, 1e15));
  if (vertices > max_elements || faces > max_elements)
    throw MeshError(path, fmt::format("the header announces {} vertices and {} faces, more than the limit of {}",
                                      vertices, faces, max_elements));
  const long long body = static_cast<long long>(lines.size() - next);
  if (body < vertices + faces)
    throw MeshError(path, fmt::format("the header announces {} vertices and {} faces, but the file holds only {} "
                                      "lines of data (truncated, or the counts are wrong)",
                                      vertices, faces, body));
  if (body > vertices + faces)
    throw MeshError(path, fmt::format("the header announces {} vertices and {} faces, but the file holds more lines "
                                      "of data (the counts are wrong)",
                                      vertices, faces));

  RawMesh raw;
  raw.positions.reserve(static_cast<size_t>(vertices));
  // x y z [w] [normal] [colour] [texcoords]: what is fixed by the header; the colour takes the rest.
  const int fixed = 3 + (k.homogeneous ? 1 : 0) + (k.normals ? 3 : 0) + (k.texcoords ? 2 : 0);
  const std::string layout =
      fmt::format("x y z{}{}{}{}", k.homogeneous ? " w" : "", k.normals ? " nx ny nz" : "",
                  k.colours ? " and a colour (1, 3 or 4 numbers)" : "", k.texcoords ? " s t" : "");
  long long extra_numbers = 0;
  for (long long i = 0; i < vertices; ++i) {
    const Line& l = lines[static_cast<size_t>(next + i)];
    split(l.text, words);
    double x[4] = {0, 0, 0, 1};
    for (size_t w = 0; w < words.size(); ++w) {
      double value = 0;
      if (!parse_double(words[w], value))
        throw at(l, fmt::format("vertex {}: \"{}\" is not a number", i, printable(std::string(words[w]), 20)));
      if (w < 3 + (k.homogeneous ? 1u : 0u)) x[w] = value;
    }
    const int n = static_cast<int>(words.size());
    const int colour = n - fixed;
    const bool fits =
        k.colours ? (colour == 1 || colour == 3 || colour == 4) : (colour == 0 || (name == "OFF" && colour > 0));
    if (n < 3 || !fits)
      throw at(l, fmt::format("vertex {} has {} numbers, but each {} vertex is {}", i, n, name, layout));
    if (name == "OFF") extra_numbers += colour;
    for (int c = 0; c < 3 + (k.homogeneous ? 1 : 0); ++c)
      if (!std::isfinite(x[c]))
        throw at(l, fmt::format("vertex {} has a coordinate that is not finite (\"{}\")", i,
                                printable(std::string(words[static_cast<size_t>(c)]), 20)));
    for (int c = 0; c < 3 + (k.homogeneous ? 1 : 0); ++c)
      if (std::abs(x[c]) > kMaxCoordinate)
        throw at(l, fmt::format("vertex {} has {}", i, coordinate_problem(std::abs(x[c]))));
    if (k.homogeneous) {
      if (x[3] == 0) throw at(l, fmt::format("vertex {} has w = 0 (a point at infinity)", i));
      for (int c = 0; c < 3; ++c) x[c] /= x[3];
    }
    raw.positions.emplace_back(x[0], x[1], x[2]);
  }
  if (extra_numbers > 0)
    raw.warnings.push_back(
        fmt::format("{} numbers after the vertices' x y z were ignored (the header \"OFF\" announces "
                    "no normals, colours or texture coordinates)",
                    extra_numbers));

  raw.faces.reserve(static_cast<size_t>(faces));
  std::vector<int> ids;
  for (long long i = 0; i < faces; ++i) {
    const Line& l = lines[static_cast<size_t>(next + vertices + i)];
    split(l.text, words);
    for (const auto& w : words) {
      double value = 0;
      if (!parse_double(w, value))
        throw at(l, fmt::format("face {}: \"{}\" is not a number", i, printable(std::string(w), 20)));
    }
    long long n = 0;
    if (!parse_index(words[0], n) || n < 3 || n > static_cast<long long>(words.size()) - 1)  // not n + 1: LLONG_MAX
      throw at(l, fmt::format("face {} should list its vertex count and that many indices", i));
    const long long colour = static_cast<long long>(words.size()) - 1 - n;
    if (colour == 2 || colour > 4)
      throw at(l, fmt::format("face {} has {} numbers after its {} indices; a face's colour is 1, 3 or 4 numbers", i,
                              colour, n));
    ids.resize(static_cast<size_t>(n));
    for (long long c = 0; c < n; ++c) {
      long long idx = -1;
      const std::string word(words[static_cast<size_t>(c + 1)]);
      if (!parse_index(word, idx) || idx < 0 || idx >= vertices)
        throw at(l, fmt::format("face {} uses vertex index {}, but the file has {} vertices (valid: 0..{})", i,
                                printable(word, 20), vertices, vertices - 1));
      ids[static_cast<size_t>(c)] = static_cast<int>(idx);
    }
    if (const std::string problem = add_polygon(ids, i, raw.faces); !problem.empty()) throw at(l, problem);
  }
  return raw;
}

namespace {

// Little-endian 32-bit values at `at`, which the caller has checked to lie inside the text.
std::int32_t int32_at(const std::string& text, size_t at) {
  std::uint32_t u = 0;
  for (int b = 3; b >= 0; --b) u = (u << 8) | static_cast<unsigned char>(text[at + static_cast<size_t>(b)]);
  std::int32_t v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

float float32_at(const std::string& text, size_t at) {
  const std::int32_t i = int32_at(text, at);
  float f;
  std::memcpy(&f, &i, sizeof f);
  return f;
}

}  // namespace

RawMesh read_binary_off(const std::string& path, const std::string& text, long long max_elements) {
  // The data start after the keyword line ("OFF BINARY").
  const size_t keyword = text.find("BINARY");
  const size_t eol = keyword == std::string::npos ? std::string::npos : text.find('\n', keyword);
  if (eol == std::string::npos) throw MeshError(path, "binary OFF: no line break after \"OFF BINARY\"");
  size_t at = eol + 1;
  auto need = [&](size_t bytes, const std::string& what) {
    if (text.size() - at < bytes)
      throw MeshError(path, fmt::format("binary OFF: the file ends at byte {} inside {} (truncated, or the counts are "
                                        "wrong)",
                                        text.size(), what));
  };
  need(12, "the header's counts");
  const long long vertices = int32_at(text, at), faces = int32_at(text, at + 4);
  at += 12;
  if (vertices < 0 || faces < 0)
    throw MeshError(path, fmt::format("binary OFF: the header's counts ({} vertices, {} faces) are negative "
                                      "(OpenMesh's little-endian layout is read)",
                                      vertices, faces));
  if (vertices > max_elements || faces > max_elements)
    throw MeshError(path, fmt::format("the header announces {} vertices and {} faces, more than the limit of {}",
                                      vertices, faces, max_elements));
  // Each vertex is 12 bytes and each face at least 16: counts the file cannot hold are refused at once.
  if (static_cast<long long>(text.size() - at) < 12 * vertices + 16 * faces)
    throw MeshError(path, fmt::format("the header announces {} vertices and {} faces, but the file has only {} bytes "
                                      "(truncated, or the counts are wrong)",
                                      vertices, faces, text.size()));
  RawMesh raw;
  raw.positions.reserve(static_cast<size_t>(vertices));
  for (long long i = 0; i < vertices; ++i, at += 12) {
    double x[3];
    for (int c = 0; c < 3; ++c) {
      x[c] = float32_at(text, at + 4 * static_cast<size_t>(c));
      if (!std::isfinite(x[c])) throw MeshError(path, fmt::format("vertex {} has a coordinate that is not finite", i));
      if (std::abs(x[c]) > kMaxCoordinate)
        throw MeshError(path, fmt::format("vertex {} has {}", i, coordinate_problem(std::abs(x[c]))));
    }
    raw.positions.emplace_back(x[0], x[1], x[2]);
  }
  std::vector<int> ids;
  for (long long i = 0; i < faces; ++i) {
    need(4, fmt::format("face {}", i));
    const long long n = int32_at(text, at);
    at += 4;
    if (n < 3) throw MeshError(path, fmt::format("face {} has {} corners; a face has at least 3", i, n));
    need(4 * static_cast<size_t>(n), fmt::format("face {}'s {} indices", i, n));
    ids.resize(static_cast<size_t>(n));
    for (long long c = 0; c < n; ++c, at += 4) {
      const long long idx = int32_at(text, at);
      if (idx < 0 || idx >= vertices)
        throw MeshError(path, fmt::format("face {} uses vertex index {}, but the file has {} vertices (valid: 0..{})",
                                          i, idx, vertices, vertices - 1));
      ids[static_cast<size_t>(c)] = static_cast<int>(idx);
    }
    if (const std::string problem = add_polygon(ids, i, raw.faces); !problem.empty()) throw MeshError(path, problem);
  }
  if (at != text.size())
    raw.warnings.push_back(fmt::format("binary OFF: {} bytes after the last face were ignored", text.size() - at));
  return raw;
}

}  // namespace isoring::mesh_io
