#include "sticky/io/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "sticky/io/trajectory.h"

namespace sticky::io {
namespace {

std::string Mib(size_t bytes) {
  return std::to_string(bytes >> 20) + " MiB";
}

// closes the descriptor on every way out
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void FailAt(const std::string& name, size_t line, const std::string& why) {
  throw InputError(name + ":" + std::to_string(line) + ": " + why);
}

}  // namespace

std::string ReadInputFile(const std::string& path, size_t cap, std::string_view what) {
  const std::string kind(what);
  // O_NONBLOCK: opening a FIFO with no writer must not wait; the type is checked next
  const Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0)
    throw InputError(path + ": cannot open " + kind + " (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(f.fd, &st) != 0)
    throw InputError(path + ": cannot open " + kind + " (" + std::strerror(errno) + ")");
  if (S_ISDIR(st.st_mode)) throw InputError(path + ": is a folder, not a " + kind);
  if (!S_ISREG(st.st_mode))
    throw InputError(path + ": is not a regular file (a device or a pipe); a " + kind +
                     " must be a file");
  if (static_cast<unsigned long long>(st.st_size) > cap)
    throw InputError(path + ": " + std::to_string(st.st_size) + " bytes, over the " + Mib(cap) +
                     " cap for a " + kind);
  std::string out;
  out.resize(static_cast<size_t>(st.st_size));
  size_t got = 0;
  // a file that grows while read is read to the cap and no further
  for (;;) {
    if (got == out.size()) {
      if (out.size() > cap) break;
      out.resize(std::min(cap + 1, std::max<size_t>(out.size() * 2, 4096)));
    }
    const ssize_t n = ::read(f.fd, out.data() + got, out.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": cannot read " + kind + " (" + std::strerror(errno) + ")");
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  if (got > cap) throw InputError(path + ": over the " + Mib(cap) + " cap for a " + kind);
  out.resize(got);
  return out;
}

std::string Excerpt(std::string_view text, size_t max) {
  std::string out;
  const bool cut = text.size() > max;
  if (cut) text = text.substr(0, max);
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 32 || c > 126) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  if (cut) out += "...";
  return out;
}

void CheckTomlNesting(std::string_view text, const std::string& name) {
  // a scanner of TOML's lexical structure only: strings, comments, brackets and where keys
  // stand; anything it passes that is not TOML, toml++ reports afterwards
  std::vector<char> open;  // '[' or '{' (a header's brackets are not pushed)
  size_t line = 1;
  bool key = true;      // at a key: the start of a line at the top, or after { or , in a table
  bool header = false;  // inside a [table] header
  int parts = 1;        // the key's dotted parts so far
  const size_t n = text.size();
  auto starts = [&](size_t i, std::string_view s) { return text.substr(i, s.size()) == s; };
  for (size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      if (open.empty()) {
        key = true;
        parts = 1;
        header = false;
      }
      continue;
    }
    if (c == '#') {
      while (i + 1 < n && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      // basic or literal string, one line or three quotes for several
      const bool multi = starts(i, c == '"' ? "\"\"\"" : "'''");
      const std::string_view end = multi ? (c == '"' ? "\"\"\"" : "'''") : std::string_view(&c, 1);
      i += multi ? 3 : 1;
      while (i < n && !starts(i, end)) {
        if (text[i] == '\n') {
          if (!multi) break;  // toml++ reports the unterminated string
          ++line;
        }
        if (c == '"' && text[i] == '\\' && i + 1 < n) {
          if (text[i + 1] == '\n') ++line;
          ++i;
        }
        ++i;
      }
      if (i < n && starts(i, end))
        i += end.size() - 1;
      else if (i < n)
        --i;  // the newline that ended it is counted next
      continue;
    }
    const bool in_table = !open.empty() && open.back() == '{';
    if ((key || header) && c == '.') {
      if (++parts > kMaxTomlKeyParts)
        FailAt(name, line,
               "a key of more than " + std::to_string(kMaxTomlKeyParts) + " dotted parts");
      continue;
    }
    if (c == '=' && (key || in_table)) {
      key = false;
      parts = 1;
      continue;
    }
    if (c == '[' && (header || (key && open.empty()))) {
      header = true;  // [table] or [[array of tables]]
      key = false;
      continue;
    }
    if (c == ']' && header) continue;
    if (c == '[' || c == '{') {
      open.push_back(c);
      if (static_cast<int>(open.size()) > kMaxTomlNesting)
        FailAt(name, line,
               "arrays or tables nested more than " + std::to_string(kMaxTomlNesting) + " deep");
      key = c == '{';
      parts = 1;
      continue;
    }
    if (c == ']' || c == '}') {
      if (!open.empty()) open.pop_back();
      key = false;
      continue;
    }
    if (c == ',' && in_table) {
      key = true;
      parts = 1;
    }
  }
}

void CheckXmlNesting(std::string_view text, const std::string& name) {
  size_t line = 1;
  int depth = 0;
  const size_t n = text.size();
  auto starts = [&](size_t i, std::string_view s) { return text.substr(i, s.size()) == s; };
  // moves i past the end marker (or to the end), counting lines
  auto skip_to = [&](size_t& i, std::string_view end) {
    while (i < n && !starts(i, end)) {
      if (text[i] == '\n') ++line;
      ++i;
    }
    i = std::min(n, i + end.size());
  };
  size_t i = 0;
  while (i < n) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (c != '<') {
      ++i;
      continue;
    }
    if (starts(i, "<!--")) {
      skip_to(i, "-->");
    } else if (starts(i, "<![CDATA[")) {
      skip_to(i, "]]>");
    } else if (starts(i, "<?")) {
      skip_to(i, "?>");
    } else if (starts(i, "<!") || starts(i, "</")) {
      if (text[i + 1] == '/' && depth > 0) --depth;
      skip_to(i, ">");
    } else {
      // an element's start tag: to its '>', past quoted attribute values
      char last = 0;
      ++i;
      while (i < n && text[i] != '>') {
        if (text[i] == '"' || text[i] == '\'') {
          const char q = text[i++];
          while (i < n && text[i] != q) {
            if (text[i] == '\n') ++line;
            ++i;
          }
        } else if (text[i] == '\n') {
          ++line;
        }
        if (i < n) last = text[i++];
      }
      ++i;
      if (last != '/' && ++depth > kMaxXmlDepth)
        FailAt(name, line, "elements nested more than " + std::to_string(kMaxXmlDepth) + " deep");
    }
  }
}

}  // namespace sticky::io
