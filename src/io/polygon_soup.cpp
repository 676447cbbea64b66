// Reading a file into memory and the parsing helpers every reader shares (io_common.h).

#include "io/polygon_soup.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "io/io_common.h"
#include "mrfmesh/errors.h"

namespace mrfmesh::io {

namespace {

// Closes a POSIX descriptor on every path out of read_file_bytes.
struct FdGuard {
  int fd;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_file_bytes(const std::string& path) {
  // POSIX calls rather than iostreams: errno is then reliable for the message, and a
  // directory is refused instead of reading as an empty file.
  FdGuard file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) fail(path, fmt::format("cannot open: {}", std::strerror(errno)));
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) fail(path, fmt::format("cannot read: {}", std::strerror(errno)));
  if (S_ISDIR(info.st_mode)) fail(path, "cannot read: it is a directory");

  std::string bytes;
  if (S_ISREG(info.st_mode)) bytes.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(file.fd, buffer, sizeof buffer);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      fail(path, fmt::format("cannot read: {}", std::strerror(errno)));
    }
    bytes.append(buffer, static_cast<std::size_t>(got));
  }
  return bytes;
}

// ---- errors -------------------------------------------------------------------------

void fail(const std::string& path, std::string_view problem) {
  throw InputError(fmt::format("{}: {}", path, problem));
}

void fail_at_line(const std::string& path, int line, std::string_view problem) {
  throw InputError(fmt::format("{}: line {}: {}", path, line, problem));
}

std::string count_of(std::uint64_t n, std::string_view singular, std::string_view plural) {
  return fmt::format("{} {}", n, n == 1 ? singular : plural);
}

std::string format_double(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

const char* nonfinite_problem(const std::array<double, 3>& p) {
  for (double c : p)
    if (std::isnan(c)) return "a NaN coordinate";
  for (double c : p)
    if (std::isinf(c)) return "an infinite coordinate";
  return nullptr;
}

// ---- numbers ------------------------------------------------------------------------

namespace {

// from_chars rejects a leading '+', which some exporters write.
std::string_view strip_plus(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
  return token;
}

// For a decimal token that from_chars found out of range: true when its magnitude is
// below 1 (an underflow, which rounds to zero) rather than above (an overflow).
bool magnitude_below_one(std::string_view token) {
  std::size_t i = (!token.empty() && (token[0] == '-' || token[0] == '+')) ? 1 : 0;
  // Decimal order of the first non-zero digit relative to the point.
  std::int64_t order = 0;
  bool seen_point = false, seen_digit = false;
  std::int64_t digits_before_point = 0, zeros_after_point = 0;
  for (; i < token.size() && token[i] != 'e' && token[i] != 'E'; ++i) {
    const char c = token[i];
    if (c == '.') {
      seen_point = true;
    } else if (!seen_digit && c == '0') {
      if (seen_point) ++zeros_after_point;
    } else {
      if (!seen_digit) seen_digit = true;
      if (!seen_point) ++digits_before_point;
    }
  }
  order = digits_before_point > 0 ? digits_before_point - 1 : -(zeros_after_point + 1);
  std::int64_t exponent = 0;
  if (i < token.size()) {
    std::string_view e = strip_plus(token.substr(i + 1));
    const auto r = std::from_chars(e.data(), e.data() + e.size(), exponent);
    // An exponent beyond 64 bits: its sign alone decides.
    if (r.ec == std::errc::result_out_of_range) return !e.empty() && e[0] == '-';
  }
  // The order and exponent are both bounded by the token length or 2^63, so compare
  // without adding (no overflow): below one means order + exponent < 0.
  return exponent < -order;
}

}  // namespace

NumberParse parse_double(std::string_view token, double& out) {
  token = strip_plus(token);
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, out, std::chars_format::general);
  if (result.ptr != end || token.empty()) return NumberParse::NotANumber;
  if (result.ec == std::errc::result_out_of_range) {
    if (!magnitude_below_one(token)) return NumberParse::TooLarge;
    out = token[0] == '-' ? -0.0 : 0.0;
    return NumberParse::Ok;
  }
  if (result.ec != std::errc()) return NumberParse::NotANumber;
  return NumberParse::Ok;
}

bool parse_int64(std::string_view token, std::int64_t& out) {
  token = strip_plus(token);
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, out);
  return !token.empty() && result.ec == std::errc() && result.ptr == end;
}

std::string number_problem(std::string_view token, NumberParse status) {
  // Binary garbage may reach here in a long "token": keep the message readable.
  std::string shown(token.substr(0, 40));
  if (token.size() > 40) shown += "...";
  if (status == NumberParse::TooLarge) return fmt::format("number '{}' is too large for a double", shown);
  return fmt::format("cannot read '{}' as a number", shown);
}

// ---- text ---------------------------------------------------------------------------

std::string_view skip_bom(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

void require_text(const std::string& path, std::string_view text, int first_line) {
  int line = first_line;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      ++line;
    } else if ((c < 0x20 && !is_blank(ch)) || c == 0x7F) {
      fail_at_line(path, line, fmt::format("byte 0x{:02X} cannot occur here: not a text file", c));
    }
  }
}

bool LineReader::next() {
  if (pos_ >= text_.size()) {
    line_ = {};
    return false;
  }
  const std::size_t newline = text_.find('\n', pos_);
  unterminated_ = newline == std::string_view::npos;
  const std::size_t end = unterminated_ ? text_.size() : newline;
  line_ = text_.substr(pos_, end - pos_);
  pos_ = unterminated_ ? end : end + 1;
  ++number_;
  return true;
}

void split_tokens(std::string_view line, std::vector<std::string_view>& tokens, bool hash_comments) {
  tokens.clear();
  if (hash_comments) line = line.substr(0, line.find('#'));
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

std::string_view TokenStream::next() {
  while (pos_ < text_.size() && (is_blank(text_[pos_]) || text_[pos_] == '\n')) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  const std::size_t start = pos_;
  while (pos_ < text_.size() && !is_blank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
  return text_.substr(start, pos_ - start);
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace mrfmesh::io
