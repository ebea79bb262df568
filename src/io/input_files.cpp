#include "src/io/input_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "models/errors.hpp"

namespace gearopt::io {

namespace {

std::string sizeText(std::uintmax_t bytes) {
  char text[32] = {};
  if (bytes >= (1u << 20)) {
    std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / (1u << 20));
  } else if (bytes >= 1024) {
    std::snprintf(text, sizeof text, "%.1f KiB", static_cast<double>(bytes) / 1024);
  } else {
    std::snprintf(text, sizeof text, "%ju bytes", bytes);
  }
  return text;
}

std::string limitText(std::uintmax_t bytes) {
  return bytes % (1u << 20) == 0 ? std::to_string(bytes >> 20) + " MiB" : sizeText(bytes);
}

std::string kindOfFile(mode_t mode) {
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void tooLarge(const std::string& name, std::uintmax_t bytes, InputKind kind, bool atLeast) {
  throw InputError(name + ": too large for a " + std::string(inputKindName(kind)) + ": " + (atLeast ? "more than " : "") +
                   sizeText(bytes) + " (expected at most " + limitText(inputLimit(kind)) + ")");
}

// Reads at most limit + 1 bytes: one more tells the file is over the limit.
std::string readLimited(int fd, const std::string& name, InputKind kind) {
  const std::uintmax_t limit = inputLimit(kind);
  std::string text;
  std::vector<char> chunk(1 << 16);
  for (;;) {
    const ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(name + ": cannot read: " + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(n));
    if (text.size() > limit) tooLarge(name, limit, kind, true);
  }
  return text;
}

// The length of the UTF-8 sequence starting at text[i], or 0 if it is not one (RFC 3629).
std::size_t sequenceLength(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char low = 0x80, high = 0xBF;  // the second byte's range
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) low = 0xA0;   // no overlong forms
    if (c == 0xED) high = 0x9F;  // no surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) low = 0x90;
    if (c == 0xF4) high = 0x8F;  // at most U+10FFFF
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

char hexDigit(unsigned v) { return "0123456789ABCDEF"[v & 0xF]; }

std::string byteText(unsigned char c) { return std::string("0x") + hexDigit(c >> 4) + hexDigit(c); }

constexpr const char* kUtf8Expected = "expected UTF-8 text; convert the file, e.g. iconv -f latin1 -t utf-8";

}  // namespace

std::uintmax_t inputLimit(InputKind kind) {
  switch (kind) {
    case InputKind::Model: return 4u << 20;
    case InputKind::Profile: return 4u << 20;
    case InputKind::Study: return 1u << 20;
    case InputKind::Chart: return 256u << 20;
  }
  return 1u << 20;
}

std::string_view inputKindName(InputKind kind) {
  switch (kind) {
    case InputKind::Model: return "model file";
    case InputKind::Profile: return "digitised profile file";
    case InputKind::Study: return "study file";
    case InputKind::Chart: return "profile chart";
  }
  return "input file";
}

std::string readInputFile(const std::filesystem::path& file, InputKind kind) {
  std::string text;
  std::string name = file.string();
  if (file == "-") {
    name = "standard input";
    text = readLimited(STDIN_FILENO, name, kind);
  } else {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0) throw InputError(name + ": cannot read: " + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) throw InputError(name + ": cannot read: it is a directory");
    if (!S_ISREG(st.st_mode)) {
      throw InputError(name + ": cannot read: " + kindOfFile(st.st_mode) + ", not a regular file (expected a " +
                       std::string(inputKindName(kind)) + ")");
    }
    if (static_cast<std::uintmax_t>(st.st_size) > inputLimit(kind)) {
      tooLarge(name, static_cast<std::uintmax_t>(st.st_size), kind, false);
    }
    // O_NONBLOCK: if the name now is a FIFO, opening it does not wait for a writer.
    const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) throw InputError(name + ": cannot read: " + std::strerror(errno));
    struct stat opened {};
    if (::fstat(fd, &opened) != 0 || !S_ISREG(opened.st_mode)) {
      ::close(fd);
      throw InputError(name + ": cannot read: " + kindOfFile(opened.st_mode) + ", not a regular file (expected a " +
                       std::string(inputKindName(kind)) + ")");
    }
    try {
      text = readLimited(fd, name, kind);
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::close(fd);
  }
  if (auto problem = utf8Problem(text, name)) throw InputError(*problem);
  return text;
}

std::optional<std::size_t> invalidUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = sequenceLength(text, i);
    if (n == 0) return i;
    i += n;
  }
  return std::nullopt;
}

std::optional<std::string> utf8Problem(std::string_view text, const std::string& name) {
  const auto bad = invalidUtf8(text);
  if (!bad) return std::nullopt;
  std::size_t line = 1, lineStart = 0;
  for (std::size_t i = 0; i < *bad; ++i) {
    if (text[i] == '\n') {
      ++line;
      lineStart = i + 1;
    }
  }
  return name + ":" + std::to_string(line) + ": not UTF-8 text: byte " +
         byteText(static_cast<unsigned char>(text[*bad])) + " at column " + std::to_string(*bad - lineStart + 1) +
         " (" + kUtf8Expected + ")";
}

void requireUtf8(std::string_view text, const std::string& what) {
  if (const auto bad = invalidUtf8(text)) {
    throw InputError(what + ": not UTF-8 text: byte " + byteText(static_cast<unsigned char>(text[*bad])) +
                     " at byte " + std::to_string(*bad + 1) +
                     " (expected UTF-8 text: the JSON output records names and paths)");
  }
}

std::string excerpt(std::string_view text, std::size_t limit) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size() && out.size() < limit) {
    std::size_t n = sequenceLength(text, i);
    if (n == 0) {
      out += '?';
      ++i;
      continue;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (n == 1 && (c < 0x20 || c == 0x7F)) {
      out += c == '\n' ? std::string("\\n") : std::string("?");
    } else {
      out.append(text.substr(i, n));
    }
    i += n;
  }
  if (i < text.size()) out += "…";
  return out;
}

YamlDepth yamlDepth(std::string_view text) {
  YamlDepth deepest;
  std::vector<std::size_t> block;  // columns of the open block nodes
  int flow = 0;                    // open [ and {
  char quote = 0;                  // inside '…' or "…" (flow scalars may span lines)
  int line = 0;
  const auto note = [&](int depth) {
    deepest.depth = std::max(deepest.depth, depth);
    if (depth > kMaxYamlDepth && deepest.line == 0) deepest.line = line;
  };
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view row = text.substr(start, end - start);
    ++line;
    std::size_t col = 0;
    if (flow == 0 && quote == 0) {
      while (col < row.size() && row[col] == ' ') ++col;
      const bool blank = col >= row.size() || row[col] == '#' || row[col] == '\r';
      if (!blank) {
        while (!block.empty() && block.back() >= col) block.pop_back();
        // "- - x": each dash opens a sequence item one level deeper.
        while (col < row.size() && row[col] == '-' && (col + 1 == row.size() || row[col + 1] == ' ')) {
          block.push_back(col);
          ++col;
          while (col < row.size() && row[col] == ' ') ++col;
        }
        if (col < row.size() && row[col] != '#') block.push_back(col);
      }
    }
    for (std::size_t i = col; i < row.size(); ++i) {
      const char c = row[i];
      if (quote) {
        if (c == '\\' && quote == '"') {
          ++i;
        } else if (c == quote) {
          quote = 0;
        }
        continue;
      }
      if (c == '#' && (i == 0 || row[i - 1] == ' ' || row[i - 1] == '\t')) break;
      if ((c == '\'' || c == '"') && (i == 0 || std::strchr(" \t[{,:", row[i - 1]))) {
        quote = c;
      } else if (c == '[' || c == '{') {
        ++flow;
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      }
      note(static_cast<int>(block.size()) + flow);
    }
    note(static_cast<int>(block.size()) + flow);
    start = end + 1;
  }
  return deepest;
}

std::string yamlDepthText(const YamlDepth& d) {
  return "YAML nested more than " + std::to_string(kMaxYamlDepth) + " levels deep (" + std::to_string(d.depth) +
         " at the deepest): not read (expected at most " + std::to_string(kMaxYamlDepth) +
         " levels; a model's or a study's keys are at most 4 deep)";
}

}  // namespace gearopt::io
