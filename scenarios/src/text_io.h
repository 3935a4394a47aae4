#pragma once
// File helpers shared by the readers and writers: whole-file reads with clear errors, strict
// parsing of whitespace-separated numbers, directory creation.

#include <cstdint>
#include <string>
#include <vector>

namespace gleanmer::scenarios::detail {

// Whole file; InputError "<path>: cannot open: <reason>" if it cannot be read.
std::string readTextFile(const std::string& path);
std::vector<std::uint8_t> readBinaryFile(const std::string& path);
// Whole or absent (gleanmer::output_file); InputError naming the path on failure.
void writeTextFile(const std::string& path, const std::string& text);
void writeBinaryFile(const std::string& path, const void* data, std::size_t size);
// Creates `dir` and its parents; InputError on failure.
void makeDirectories(const std::string& dir);

// Splits a line at blanks and parses every token as a finite-or-not double (strict: the whole
// token must be a number). False if some token is not a number; `bad` is then that token.
bool parseNumbers(const std::string& line, std::vector<double>& out, std::string& bad);
// Line with leading/trailing blanks (and a trailing '\r') removed.
std::string trim(const std::string& s);
// Lines of a text file (without '\n').
std::vector<std::string> splitLines(const std::string& text);

}  // namespace gleanmer::scenarios::detail
