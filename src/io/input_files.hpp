// Reading the run's input files, bounded and checked at the edge (docs/contract.md "Outputs land
// whole", "Limits"): only a regular file (or '-', standard input) is read, so a device such as
// /dev/zero or a FIFO is refused at once instead of read forever; each kind of input has a size
// limit, named in the message; the text must be UTF-8 (the JSON records names and paths), a
// problem named FILE:LINE; YAML may nest only so deep. Messages quote foreign content only as a
// short excerpt (a study whose model: is /etc/passwd must not print it).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace gearopt::io {

enum class InputKind { Model, Profile, Study, Chart };

// The largest file of each kind, bytes: a model or a .MOD profile 4 MiB (a DANST-PC file is 50
// lines, a YAML model with a fitted spline a few kB), a study 1 MiB, a profile chart 256 MiB (1
// million points per gear at about 60 bytes a row, with room to spare).
std::uintmax_t inputLimit(InputKind kind);
std::string_view inputKindName(InputKind kind);  // "model file", ...

// The whole text of `file` ('-': standard input), checked as above; any problem is an InputError
// "FILE: …" or "FILE:LINE: …".
std::string readInputFile(const std::filesystem::path& file, InputKind kind);

// Where `text` stops being UTF-8 (byte offset), if it does. Overlong forms, surrogates and code
// points above U+10FFFF are not UTF-8.
std::optional<std::size_t> invalidUtf8(std::string_view text);

// "FILE:LINE: not UTF-8 text: byte 0xFF at column 7 (expected …)" for the first bad byte, if any.
std::optional<std::string> utf8Problem(std::string_view text, const std::string& name);

// An option or argument given on the command line or through a face: an InputError
// "WHAT: not UTF-8 text: byte 0xFF at byte 3 (expected …)" if it is not UTF-8.
void requireUtf8(std::string_view text, const std::string& what);

// At most `limit` bytes of foreign text for a message, cut at a character boundary, with control
// characters shown as '?' and "…" when cut.
std::string excerpt(std::string_view text, std::size_t limit = 60);

// The deepest nesting of YAML collections in `text` (block indentation, "- " items, flow [ and
// {), and the first line past kMaxYamlDepth; YAML deeper than kMaxYamlDepth is refused before
// yaml-cpp recurses into it.
inline constexpr int kMaxYamlDepth = 64;
struct YamlDepth {
  int depth = 0;  // the deepest nesting
  int line = 0;   // the first line nested deeper than kMaxYamlDepth (0: none)
};
YamlDepth yamlDepth(std::string_view text);
// "YAML nested more than 64 levels deep (N here): not read (expected …)", for FILE:LINE: d.line.
std::string yamlDepthText(const YamlDepth& d);

}  // namespace gearopt::io
