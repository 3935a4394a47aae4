#pragma once
// Helpers shared by the fuzz targets: a scratch folder for readers that take paths, and the
// split of one fuzz input into the files of a sequence folder.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gleanmer::fuzz {

// A folder of this process under the system temp folder (created once, removed at exit).
std::filesystem::path scratchDir();
// scratchDir(), emptied: a folder reader sees only the files of the current input.
std::filesystem::path freshScratchDir();

void writeFile(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

// The input cut at every line "%%" (the three bytes "\n%%\n" end a part), at most `max_parts`
// parts; a multi-file input stays editable as text and lets the fuzzer grow each file on its own.
std::vector<std::span<const std::uint8_t>> splitParts(const std::uint8_t* data, std::size_t size,
                                                      std::size_t max_parts);

}  // namespace gleanmer::fuzz
