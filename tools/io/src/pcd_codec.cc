// PCD (ascii, binary, binary_compressed) without PCL: the header, the three encodings and
// PCL's column-wise LZF layout for binary_compressed (Debian's liblzf, the same LZF that PCL
// bundles). tests/io/pcd_codec_test.cc checks it bit for bit against PCL's own reader and writer.
#include <lzf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cloud_codec.h"
#include "etde/io/errors.h"
#include "number_text.h"

namespace etde::io::detail {

namespace {

namespace fs = std::filesystem;

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<CloudField> fields;
  std::uint32_t point_step = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::size_t points = 0;
  PcdData data = PcdData::kBinary;
  std::size_t data_offset = 0;  // first byte after the DATA line
};

std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  line = TrimSpace(line);
  while (!line.empty()) {
    const std::size_t end = line.find_first_of(" \t");
    words.push_back(line.substr(0, end));
    line = end == std::string_view::npos ? std::string_view() : TrimSpace(line.substr(end));
  }
  return words;
}

constexpr std::uint64_t kMaxPointStep = 65536;

// a × b, or nullopt when it does not fit a size_t.
std::optional<std::size_t> Product(std::size_t a, std::size_t b) {
  std::size_t product = 0;
  if (__builtin_mul_overflow(a, b, &product)) return std::nullopt;
  return product;
}

// The bytes after the header: what the declared points must fit in.
std::uintmax_t BodyBytes(const fs::path& file, const PcdHeader& h) {
  const std::uintmax_t size = FileSizeOf(file);
  return size - std::min<std::uintmax_t>(size, h.data_offset);
}

[[noreturn]] void BadHeader(const fs::path& file, const std::string& what) {
  FailFile(file, "not a valid PCD file (" + what + ")");
}

std::uint32_t HeaderNumber(const fs::path& file, std::string_view keyword, std::string_view word) {
  const std::optional<std::uint32_t> value = ParseNumber<std::uint32_t>(word);
  if (!value) {
    BadHeader(file, Cat(keyword, " '", word, "' is not a non-negative integer"));
  }
  return *value;
}

// The header as PCL 1.13 reads it: '#' comment lines, then VERSION FIELDS SIZE TYPE COUNT WIDTH
// HEIGHT VIEWPOINT POINTS DATA (COUNT optional, 1 each; HEIGHT optional, 1).
PcdHeader ReadHeader(const fs::path& file, std::ifstream& in) {
  PcdHeader h;
  std::vector<std::string_view> names, sizes, types, counts;
  std::deque<std::string> keep;  // the lines the views above point into (deque: they stay put)
  bool have_width = false;
  bool have_height = false;
  std::optional<std::size_t> points;
  std::string line;
  bool data_seen = false;
  int lines = 0;
  while (!data_seen && std::getline(in, line)) {
    if (++lines > 64) BadHeader(file, "no DATA line in the first 64 lines");
    keep.push_back(line);
    const std::vector<std::string_view> w = Words(keep.back());
    if (w.empty() || w[0].front() == '#') continue;
    const std::string_view key = w[0];
    const std::vector<std::string_view> args(w.begin() + 1, w.end());
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      names = args;
    } else if (key == "SIZE") {
      sizes = args;
    } else if (key == "TYPE") {
      types = args;
    } else if (key == "COUNT") {
      counts = args;
    } else if (key == "WIDTH" && args.size() == 1) {
      h.width = HeaderNumber(file, key, args[0]);
      have_width = true;
    } else if (key == "HEIGHT" && args.size() == 1) {
      h.height = HeaderNumber(file, key, args[0]);
      have_height = true;
    } else if (key == "POINTS" && args.size() == 1) {
      points = HeaderNumber(file, key, args[0]);
    } else if (key == "DATA" && args.size() == 1) {
      if (args[0] == "ascii") {
        h.data = PcdData::kAscii;
      } else if (args[0] == "binary") {
        h.data = PcdData::kBinary;
      } else if (args[0] == "binary_compressed") {
        h.data = PcdData::kBinaryCompressed;
      } else {
        BadHeader(file, Cat("DATA '", args[0], "' is not ascii, binary or binary_compressed"));
      }
      data_seen = true;
    } else {
      BadHeader(file, "the header could not be parsed: line " + std::to_string(lines));
    }
  }
  if (!data_seen) BadHeader(file, "the header could not be parsed: no DATA line");
  if (names.empty()) BadHeader(file, "no FIELDS line in the header");
  if (sizes.size() != names.size() || types.size() != names.size() ||
      (!counts.empty() && counts.size() != names.size())) {
    BadHeader(file, "FIELDS, SIZE, TYPE and COUNT do not have one entry per field");
  }
  if (!have_width) BadHeader(file, "no WIDTH line in the header");
  if (!have_height) h.height = 1;
  h.points = static_cast<std::size_t>(h.width) * h.height;
  if (points && *points != h.points) {
    BadHeader(file, "WIDTH " + std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) +
                        " is not POINTS " + std::to_string(*points));
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    CloudField f;
    f.name = std::string(names[i]);
    f.size = HeaderNumber(file, "SIZE", sizes[i]);
    f.count = counts.empty() ? 1 : HeaderNumber(file, "COUNT", counts[i]);
    if (types[i] != "F" && types[i] != "I" && types[i] != "U")
      BadHeader(file, Cat("TYPE '", types[i], "' of field '", names[i], "' is not F, I or U"));
    f.type = types[i].front();
    const bool size_ok = f.type == 'F' ? (f.size == 4 || f.size == 8)
                                       : (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
    if (!size_ok || f.count == 0) {
      BadHeader(file, Cat("field '", names[i], "' has SIZE ", sizes[i], " TYPE ", types[i],
                          " COUNT ", f.count == 0 ? "0" : "n"));
    }
    // A record beyond 64 KiB is no point cloud anyone writes (and would overflow the offsets).
    const std::uint64_t step = std::uint64_t{h.point_step} + std::uint64_t{f.size} * f.count;
    if (step > kMaxPointStep) {
      BadHeader(file, Cat("field '", names[i], "' makes a point record of ", std::to_string(step),
                          " bytes (at most ", std::to_string(kMaxPointStep), ")"));
    }
    f.offset = h.point_step;
    h.point_step = static_cast<std::uint32_t>(step);
    h.fields.push_back(std::move(f));
  }
  const std::streamoff offset = in.tellg();
  h.data_offset = offset < 0 ? FileSizeOf(file) : static_cast<std::size_t>(offset);
  return h;
}

// One ascii token as PCL's reader takes it: "nan" is a quiet NaN, anything else a number.
std::optional<float> AsciiFloat(std::string_view token) {
  if (token == "nan" || token == "NaN" || token == "-nan" || token == "NAN")
    return std::numeric_limits<float>::quiet_NaN();
  return ParseNumber<float>(token);
}

// Exactly `points` non-empty lines of one number (or nan) per field element each; the values
// of 4-byte float fields are stored into the records, other fields are only checked.
void ReadAsciiBody(const fs::path& file, std::ifstream& in, const PcdHeader& h,
                   std::vector<std::uint8_t>& records) {
  std::size_t tokens = 0;
  for (const CloudField& f : h.fields) tokens += f.count;
  // Byte offset in the record of each token if it is a float32 element, else npos.
  std::vector<std::size_t> store;
  store.reserve(tokens);
  for (const CloudField& f : h.fields) {
    for (std::uint32_t k = 0; k < f.count; ++k)
      store.push_back(f.type == 'F' && f.size == 4 ? f.offset + 4 * k : std::string::npos);
  }
  // Every point line holds at least one character per token: a header declaring more points
  // than that is a truncated (or corrupt) file, found before allocating for them.
  const std::uintmax_t body = BodyBytes(file, h);
  if (tokens == 0 || h.points > body / tokens) {
    FailFile(file, "the header declares " + std::to_string(h.points) + " points of " +
                       std::to_string(tokens) + " values, more than the " + std::to_string(body) +
                       " bytes of point data can hold (truncated?)");
  }
  records.assign(h.points * h.point_step, 0);
  std::string line;
  std::size_t lines = 0;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::string_view rest = TrimSpace(line);
    if (rest.empty()) continue;
    if (lines == h.points) {
      FailFile(file, "holds more point lines than the header declares (" +
                         std::to_string(h.points) + "); line " + std::to_string(line_number));
    }
    std::uint8_t* record = records.data() + lines * h.point_step;
    ++lines;
    std::size_t found = 0;
    while (!rest.empty()) {
      const std::size_t end = rest.find_first_of(" \t");
      const std::string_view token = rest.substr(0, end);
      const std::optional<float> value = AsciiFloat(token);
      const bool stored = found < tokens && store[found] != std::string::npos;
      if (!value && (stored || !ParseNumber<double>(token))) {
        FailFile(file, "point data line " + std::to_string(line_number) + ": '" +
                           std::string(token) + "' is not a number" +
                           (stored ? " within the range of a float32 field" : ""));
      }
      if (stored) std::memcpy(record + store[found], &*value, 4);
      ++found;
      rest = end == std::string_view::npos ? std::string_view() : TrimSpace(rest.substr(end));
    }
    if (found != tokens) {
      FailFile(file, "point data line " + std::to_string(line_number) + ": " +
                         std::to_string(found) + " values, expected " + std::to_string(tokens));
    }
  }
  if (lines != h.points) {
    FailFile(file, "holds " + std::to_string(lines) + " point lines where the header declares " +
                       std::to_string(h.points) + " (truncated?)");
  }
}

void ReadBinaryBody(const fs::path& file, std::ifstream& in, const PcdHeader& h,
                    std::vector<std::uint8_t>& records) {
  const std::optional<std::size_t> body = Product(h.points, h.point_step);
  const std::uintmax_t have = BodyBytes(file, h);
  // Trailing bytes are accepted: PCL 1.13's own PCLPointCloud2 writer pads files by a page.
  if (!body || have < *body) {
    FailFile(file, "binary point data is " + std::to_string(have) + " bytes, the header declares " +
                       std::to_string(h.points) + " points of " + std::to_string(h.point_step) +
                       " bytes = " + (body ? std::to_string(*body) : std::string("too many")) +
                       " bytes (truncated)");
  }
  records.resize(*body);
  in.read(reinterpret_cast<char*>(records.data()), static_cast<std::streamsize>(*body));
  if (!in) FailFile(file, "cannot read the binary point data");
}

// Fields named "_" are padding: PCL leaves them out of the compressed columns.
bool IsPadding(const CloudField& f) {
  return f.name == "_";
}

// The records come back without the padding fields: `h` is changed to that layout (padding
// may declare any size, which must not decide the allocation).
void ReadCompressedBody(const fs::path& file, std::ifstream& in, PcdHeader& h,
                        std::vector<std::uint8_t>& records) {
  std::uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
  in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
  if (!in) FailFile(file, "compressed point data is missing (truncated)");
  // The unpadded record: what one point contributes to the columns (point_step ≤ 64 KiB).
  std::size_t unpadded = 0;
  for (const CloudField& f : h.fields)
    if (!IsPadding(f)) unpadded += static_cast<std::size_t>(f.size) * f.count;
  const std::optional<std::size_t> body = Product(h.points, unpadded);
  if (!body || sizes[1] != *body) {
    FailFile(file, "compressed data expands to " + std::to_string(sizes[1]) +
                       " bytes, the header declares " +
                       (body ? std::to_string(*body) : std::string("more")) + " (corrupt)");
  }
  const std::uintmax_t have = BodyBytes(file, h);
  if (have < 8ull + sizes[0]) {
    FailFile(file, "compressed point data is " +
                       std::to_string(have - std::min<std::uintmax_t>(have, 8)) +
                       " bytes, expected " + std::to_string(sizes[0]) + " (truncated)");
  }
  // LZF encodes at most 264 bytes in a 3-byte back reference: no valid stream expands by more
  // than 88 times (this bounds the allocation by the file's size).
  if (sizes[1] / 88 > sizes[0] + 1u) {
    FailFile(file, "compressed data of " + std::to_string(sizes[0]) + " bytes cannot expand to " +
                       std::to_string(sizes[1]) + " (corrupt)");
  }
  std::vector<std::uint8_t> packed(sizes[0]);
  in.read(reinterpret_cast<char*>(packed.data()), static_cast<std::streamsize>(sizes[0]));
  if (!in) FailFile(file, "cannot read the compressed point data");
  std::vector<std::uint8_t> columns(*body);
  if (*body > 0) {
    const unsigned int got = lzf_decompress(packed.data(), sizes[0], columns.data(), sizes[1]);
    if (got != sizes[1]) {
      FailFile(file, "compressed point data is corrupt (LZF expanded " + std::to_string(got) +
                         " of " + std::to_string(sizes[1]) + " bytes)");
    }
  }
  // Columns (all x, all y, ...) back to records (x y z ... per point), padding left out.
  std::vector<CloudField> fields;
  std::uint32_t step = 0;
  for (const CloudField& f : h.fields) {
    if (IsPadding(f)) continue;
    fields.push_back(f);
    fields.back().offset = step;
    step += f.size * f.count;
  }
  h.fields = std::move(fields);
  h.point_step = step;
  records.assign(*body, 0);
  const std::uint8_t* column = columns.data();
  for (const CloudField& f : h.fields) {
    const std::size_t bytes = static_cast<std::size_t>(f.size) * f.count;
    for (std::size_t i = 0; i < h.points; ++i)
      std::memcpy(records.data() + i * h.point_step + f.offset, column + i * bytes, bytes);
    column += h.points * bytes;
  }
}

std::string HeaderText(const Frame& frame, std::string_view data) {
  char text[320];
  std::snprintf(text, sizeof text,
                "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                "WIDTH %u\nHEIGHT %u\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %zu\nDATA %.*s\n",
                frame.width, frame.height, frame.points.size(), static_cast<int>(data.size()),
                data.data());
  return text;
}

}  // namespace

void ReadPcd(const fs::path& file, Frame& out) {
  std::ifstream in(file, std::ios::binary);
  if (!in) FailFile(file, "cannot open the file for reading");
  PcdHeader h = ReadHeader(file, in);
  CheckXyziFields(file, h.fields, h.point_step);
  in.clear();
  in.seekg(static_cast<std::streamoff>(h.data_offset));
  std::vector<std::uint8_t> records;
  switch (h.data) {
    case PcdData::kAscii:
      ReadAsciiBody(file, in, h, records);
      break;
    case PcdData::kBinary:
      ReadBinaryBody(file, in, h, records);
      break;
    case PcdData::kBinaryCompressed:
      ReadCompressedBody(file, in, h, records);
      break;
  }
  out.width = h.width;
  out.height = h.height;
  CopyXyzi(file, h.fields, h.point_step, records.data(), h.points, out);
}

void WritePcd(const fs::path& file, const Frame& frame, CloudFormat format) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) FailFile(file, "cannot open the file for writing (is the directory writable?)");
  const std::size_t n = frame.points.size();
  switch (format) {
    case CloudFormat::kPcdAscii: {
      out << HeaderText(frame, "ascii");
      std::string text;
      char number[32];
      for (const PointXYZI& p : frame.points) {
        text.clear();
        for (float v : {p.x, p.y, p.z, p.intensity}) {
          if (!text.empty()) text += ' ';
          // 9 significant digits give every float32 back exactly.
          if (std::isnan(v)) {
            text += "nan";
          } else {
            std::snprintf(number, sizeof number, "%.9g", static_cast<double>(v));
            text += number;
          }
        }
        text += '\n';
        out << text;
      }
      break;
    }
    case CloudFormat::kPcdBinary:
      out << HeaderText(frame, "binary");
      out.write(reinterpret_cast<const char*>(frame.points.data()),
                static_cast<std::streamsize>(n * sizeof(PointXYZI)));
      break;
    case CloudFormat::kPcdBinaryCompressed: {
      out << HeaderText(frame, "binary_compressed");
      // PCL's layout: one column per field (all x, then all y, ...), LZF-compressed.
      std::vector<float> columns(4 * n);
      for (std::size_t i = 0; i < n; ++i) {
        const PointXYZI& p = frame.points[i];
        columns[i] = p.x;
        columns[n + i] = p.y;
        columns[2 * n + i] = p.z;
        columns[3 * n + i] = p.intensity;
      }
      const std::size_t bytes = columns.size() * sizeof(float);
      if (bytes > std::numeric_limits<std::uint32_t>::max() / 2)
        FailFile(file, "cannot write " + std::to_string(n) + " points compressed (too many)");
      // LZF can grow incompressible data by ~1/32; room for that and a few bytes more.
      std::vector<std::uint8_t> packed(bytes + bytes / 16 + 64);
      std::uint32_t sizes[2] = {0, static_cast<std::uint32_t>(bytes)};
      if (bytes > 0) {
        sizes[0] = lzf_compress(columns.data(), static_cast<unsigned int>(bytes), packed.data(),
                                static_cast<unsigned int>(packed.size()));
        if (sizes[0] == 0) FailFile(file, "LZF compression of the point data failed");
      }
      out.write(reinterpret_cast<const char*>(sizes), sizeof sizes);
      out.write(reinterpret_cast<const char*>(packed.data()), sizes[0]);
      break;
    }
    case CloudFormat::kPly:
      FailFile(file, "WritePcd called for PLY (internal error)");
  }
  out.close();
  if (!out) FailFile(file, "cannot write the cloud (disk full? is the directory writable?)");
}

}  // namespace etde::io::detail
