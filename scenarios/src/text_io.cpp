#include "text_io.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "gleanmer/output_file/output_file.h"
#include "gleanmer/scenarios/input_error.h"

namespace gleanmer::scenarios::detail {
namespace {

std::ifstream openForReading(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": cannot open: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  return in;
}

}  // namespace

template <typename Container>
Container readAll(const std::string& path) {
  std::ifstream in = openForReading(path);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(path + ": cannot determine the file size");
  in.seekg(0, std::ios::beg);
  Container data(static_cast<std::size_t>(size), 0);
  if (size > 0) in.read(reinterpret_cast<char*>(data.data()), size);
  if (!in || in.gcount() != size) throw InputError(path + ": read error");
  return data;
}

std::string readTextFile(const std::string& path) {
  return readAll<std::string>(path);
}

std::vector<std::uint8_t> readBinaryFile(const std::string& path) {
  return readAll<std::vector<std::uint8_t>>(path);
}

void writeBinaryFile(const std::string& path, const void* data, std::size_t size) {
  try {
    output_file::OutputFile::writeFile(path,
                                       std::string_view(static_cast<const char*>(data), size));
  } catch (const output_file::OutputFileError& e) {
    throw InputError(e.what());
  }
}

void writeTextFile(const std::string& path, const std::string& text) {
  writeBinaryFile(path, text.data(), text.size());
}

void makeDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir + ": cannot create directory: " +
                     (ec ? ec.message() : std::string("exists and is not a directory")));
  }
}

bool parseNumbers(const std::string& line, std::vector<double>& out, std::string& bad) {
  out.clear();
  const char* p = line.data();
  const char* end = p + line.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == ','))
      ++p;
    if (p >= end) break;
    const char* tok = p;
    while (p < end && *p != ' ' && *p != '\t' && *p != '\r' && *p != ',')
      ++p;
    double v = 0.0;
    const char* start = tok;
    if (*start == '+') ++start;  // from_chars does not accept a leading '+'
    const auto r = std::from_chars(start, p, v);
    if (r.ec != std::errc() || r.ptr != p) {
      bad.assign(tok, p);
      return false;
    }
    out.push_back(v);
  }
  return true;
}

std::string trim(const std::string& s) {
  std::size_t a = 0;
  std::size_t b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t'))
    ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r'))
    --b;
  return s.substr(a, b - a);
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) {
      if (start < text.size()) lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

}  // namespace gleanmer::scenarios::detail
