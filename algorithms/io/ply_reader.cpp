#include "algorithms/io/ply_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <vector>

namespace isoring::mesh_io {

namespace {

enum class Type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

const std::map<std::string, Type>& type_names() {
  static const std::map<std::string, Type> names{
      {"char", Type::int8},     {"uchar", Type::uint8},     {"int8", Type::int8},      {"uint8", Type::uint8},
      {"short", Type::int16},   {"ushort", Type::uint16},   {"int16", Type::int16},    {"uint16", Type::uint16},
      {"int", Type::int32},     {"uint", Type::uint32},     {"int32", Type::int32},    {"uint32", Type::uint32},
      {"float", Type::float32}, {"float32", Type::float32}, {"double", Type::float64}, {"float64", Type::float64}};
  return names;
}

int size_of(Type t) {
  switch (t) {
    case Type::int8:
    case Type::uint8:
      return 1;
    case Type::int16:
    case Type::uint16:
      return 2;
    case Type::int32:
    case Type::uint32:
    case Type::float32:
      return 4;
    case Type::float64:
      return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  bool list = false;
  Type count = Type::uint8;   // lists
  Type item = Type::float32;  // the value, or a list's items
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
};

enum class Format { ascii, little, big };

// One scalar of type `t` at `p`, in the file's byte order.
double decode(const char* p, Type t, bool swap) {
  unsigned char b[8];
  const int n = size_of(t);
  std::memcpy(b, p, static_cast<size_t>(n));
  if (swap) std::reverse(b, b + n);
  switch (t) {
    case Type::int8: {
      std::int8_t v;
      std::memcpy(&v, b, 1);
      return v;
    }
    case Type::uint8:
      return b[0];
    case Type::int16: {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Type::uint16: {
      std::uint16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Type::int32: {
      std::int32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Type::uint32: {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Type::float32: {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Type::float64: {
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
  }
  return 0;
}

// The data after the header as a stream of numbers: ASCII tokens with their line, or binary scalars.
class Data {
 public:
  Data(const std::string& path, const std::string& bytes, size_t start, Format format, long long first_line)
      : path_(path), bytes_(bytes), at_(start), format_(format), line_(first_line) {}

  // The next value of type `t`; `where` says which element, for the truncation message.
  double next(Type t, const std::string& where) {
    if (format_ != Format::ascii) {
      const int n = size_of(t);
      if (bytes_.size() - at_ < static_cast<size_t>(n))
        throw MeshError(path_, fmt::format("the file is truncated: it ends inside {}", where));
      const double v =
          decode(bytes_.data() + at_, t, (format_ == Format::big) == (std::endian::native == std::endian::little));
      at_ += static_cast<size_t>(n);
      return v;
    }
    while (at_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[at_]))) line_ += bytes_[at_++] == '\n';
    if (at_ >= bytes_.size())
      throw MeshError(path_, fmt::format("the data ends inside {} (truncated, or the counts are wrong)", where));
    const size_t begin = at_;
    while (at_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[at_]))) ++at_;
    const std::string word = bytes_.substr(begin, at_ - begin);
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end != word.c_str() + word.size())
      throw MeshError(path_, fmt::format("line {}: \"{}\" is not a number", line_, printable(word, 20)));
    return v;
  }
  long long line() const { return line_; }
  size_t left() const { return bytes_.size() - at_; }
  // Whether anything but white space is left (ASCII).
  bool more() {
    while (at_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[at_]))) line_ += bytes_[at_++] == '\n';
    return at_ < bytes_.size();
  }

 private:
  const std::string& path_;
  const std::string& bytes_;
  size_t at_;
  Format format_;
  long long line_;
};

}  // namespace

RawMesh read_ply(const std::string& path, const std::string& bytes, long long max_elements) {
  // The header, strictly: a line OpenMesh's reader would stumble on (it looped on some, found by
  // fuzzing) is refused with its number here too.
  std::istringstream in(bytes);
  std::string line;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0) throw MeshError(path, "not a PLY file: it does not start with \"ply\"");
  auto header_error = [&](long long line_no, const std::string& why) {
    return MeshError(path, fmt::format("PLY header line {} (\"{}\"): {}", line_no, printable(line, 60), why));
  };
  std::vector<Element> elements;
  Format format = Format::ascii;
  bool saw_format = false, saw_end = false;
  long long line_no = 1;
  while (line_no < 10000 && std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::vector<std::string> words;
    for (std::string w; ls >> w;) words.push_back(w);
    if (words.empty()) throw header_error(line_no, "an empty line");
    const std::string& word = words[0];
    if (word == "comment" || word == "obj_info") continue;
    if (word == "format") {
      if (words.size() != 3 ||
          (words[1] != "ascii" && words[1] != "binary_little_endian" && words[1] != "binary_big_endian") ||
          words[2] != "1.0")
        throw header_error(line_no, "expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
      format = words[1] == "ascii" ? Format::ascii : words[1] == "binary_little_endian" ? Format::little : Format::big;
      saw_format = true;
    } else if (word == "element") {
      if (words.size() != 3 || words[2].empty() || words[2].size() > 15 ||
          words[2].find_first_not_of("0123456789") != std::string::npos)
        throw header_error(line_no, "expected \"element NAME COUNT\" with a count of zero or more");
      elements.push_back({words[1], std::strtoll(words[2].c_str(), nullptr, 10), {}});
      if (elements.back().count > max_elements)
        throw MeshError(path, fmt::format("the header announces {} {} elements, more than the limit of {}",
                                          elements.back().count, words[1], max_elements));
    } else if (word == "property") {
      if (elements.empty()) throw header_error(line_no, "a property before any element");
      const auto& types = type_names();
      const bool list = words.size() > 1 && words[1] == "list";
      if (list ? (words.size() != 5 || !types.count(words[2]) || !types.count(words[3]))
               : (words.size() != 3 || !types.count(words[1])))
        throw header_error(line_no,
                           "expected \"property TYPE NAME\" or \"property list COUNT_TYPE ITEM_TYPE NAME\" "
                           "with PLY types (char, uchar, short, ushort, int, uint, float, double, ...)");
      Property p;
      p.list = list;
      p.name = words.back();
      if (list) {
        p.count = types.at(words[2]);
        p.item = types.at(words[3]);
        if (p.count == Type::float32 || p.count == Type::float64)
          throw header_error(line_no, "a list's count must be an integer type");
        if (elements.back().name == "vertex")
          throw header_error(line_no, "a list property on vertices is not supported");
      } else {
        p.item = types.at(words[1]);
      }
      elements.back().properties.push_back(p);
    } else if (word == "end_header") {
      saw_end = true;
      break;
    } else {
      throw header_error(line_no, "not a PLY header keyword (format, comment, element, property, end_header)");
    }
  }
  if (saw_end && !saw_format) throw MeshError(path, "the PLY header has no format line");
  if (!saw_end) throw MeshError(path, "the PLY header has no end_header line (truncated or not a PLY file)");
  const auto vertex_element =
      std::find_if(elements.begin(), elements.end(), [](const Element& e) { return e.name == "vertex"; });
  if (vertex_element == elements.end()) throw MeshError(path, "the PLY header declares no vertex element");
  const long long n_vertices = vertex_element->count;
  int xyz[3] = {-1, -1, -1};
  for (size_t k = 0; k < vertex_element->properties.size(); ++k)
    for (int c = 0; c < 3; ++c)
      if (vertex_element->properties[k].name == std::string(1, static_cast<char>('x' + c)))
        xyz[c] = static_cast<int>(k);
  if (n_vertices > 0 && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
    throw MeshError(path, "the PLY vertex element has no x, y and z properties");
  long long n_faces = 0;
  int indices = -1;
  for (const auto& e : elements)
    if (e.name == "face") {
      n_faces = e.count;
      for (size_t k = 0; k < e.properties.size(); ++k)
        if (e.properties[k].list &&
            (e.properties[k].name == "vertex_indices" || e.properties[k].name == "vertex_index"))
          indices = static_cast<int>(k);
      if (n_faces > 0 && indices < 0) throw MeshError(path, "the PLY face element has no vertex_indices list");
    }

  // Where the data begins: just after the end_header line.
  size_t start = static_cast<size_t>(in.tellg());
  if (in.tellg() < 0) start = bytes.size();
  // The smallest file that could hold what the header announces, before anything is allocated.
  long long least = 0;
  for (const auto& e : elements) {
    long long per = 0;
    for (const auto& p : e.properties) per += format == Format::ascii ? 2 : size_of(p.list ? p.count : p.item);
    least += e.count * per;
  }
  if (least > static_cast<long long>(bytes.size() - start))
    throw MeshError(path,
                    fmt::format("the header announces {} vertices and {} faces, but the file has only {} bytes of "
                                "data (truncated, or the counts are wrong)",
                                n_vertices, n_faces, bytes.size() - start));

  RawMesh raw;
  raw.positions.reserve(static_cast<size_t>(n_vertices));
  Data data(path, bytes, start, format, line_no + 1);
  std::vector<int> ids;
  for (const auto& e : elements) {
    const bool is_vertex = &e == &*vertex_element, is_face = e.name == "face";
    for (long long i = 0; i < e.count; ++i) {
      const std::string where = fmt::format("{} {}", e.name, i);
      Vec3 p = Vec3::Zero();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& prop = e.properties[k];
        if (!prop.list) {
          const double v = data.next(prop.item, where);
          if (is_vertex)
            for (int c = 0; c < 3; ++c)
              if (xyz[c] == static_cast<int>(k)) p[c] = v;
          continue;
        }
        const double count = data.next(prop.count, where);
        // Each item takes its size in binary, a digit and a space (but the last) in ASCII.
        const double least_bytes = format == Format::ascii ? 2 * count - 1 : count * size_of(prop.item);
        if (count < 0 || count != std::floor(count) || least_bytes > static_cast<double>(data.left()))
          throw MeshError(path, fmt::format("{}: a list of {} items (truncated, or not a count)", where, count));
        const bool face_list = is_face && static_cast<int>(k) == indices;
        if (face_list) ids.assign(static_cast<size_t>(count), 0);
        for (long long j = 0; j < static_cast<long long>(count); ++j) {
          const double v = data.next(prop.item, where);
          if (!face_list) continue;
          if (v < 0 || v >= static_cast<double>(n_vertices) || v != std::floor(v))
            throw MeshError(
                path, fmt::format("face {} uses vertex index {}, but the file has {} vertices (valid: 0..{})", i, v,
                                  n_vertices, n_vertices - 1));
          ids[static_cast<size_t>(j)] = static_cast<int>(v);
        }
        if (!face_list) continue;
        if (ids.size() < 3)
          throw MeshError(path, fmt::format("face {} has {} vertices; a face needs at least 3", i, ids.size()));
        if (const std::string problem = add_polygon(ids, i, raw.faces); !problem.empty())
          throw MeshError(path, problem);
      }
      if (is_vertex) {
        if (const double m = p.cwiseAbs().maxCoeff(); !(m <= kMaxCoordinate))
          throw MeshError(path, format == Format::ascii
                                    ? fmt::format("line {}: vertex {} has {}", data.line(), i, coordinate_problem(m))
                                    : fmt::format("vertex {} has {}", i, coordinate_problem(m)));
        raw.positions.push_back(p);
      }
    }
  }
  if (format == Format::ascii && data.more())
    raw.warnings.push_back(fmt::format("data after the last element (from line {}) was ignored", data.line()));
  return raw;
}

}  // namespace isoring::mesh_io
