#pragma once
// Helpers shared by the mesh readers (implemented in polygon_soup.cpp): error messages,
// locale-independent number parsing, and a line / token view of text files.
//
// Every reader works on the whole file held in memory as a string_view, so none of these
// helpers copies text; tokens are views into the file bytes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mrfmesh::io {

// ---- errors -------------------------------------------------------------------------

/// Throws InputError("<path>: <problem>").
[[noreturn]] void fail(const std::string& path, std::string_view problem);

/// Throws InputError("<path>: line <line>: <problem>").
[[noreturn]] void fail_at_line(const std::string& path, int line, std::string_view problem);

/// "1 vertex" / "3 vertices": counts in messages read as English.
std::string count_of(std::uint64_t n, std::string_view singular, std::string_view plural);

/// Shortest text that reads back to the same double (used in messages and writers).
std::string format_double(double x);

/// nullptr when all three coordinates are finite, else "a NaN coordinate" or
/// "an infinite coordinate" (NaN wins when both occur).
const char* nonfinite_problem(const std::array<double, 3>& p);

// ---- numbers ------------------------------------------------------------------------

enum class NumberParse { Ok, NotANumber, TooLarge };

/// Parses the whole token as a double with std::from_chars (exact, locale independent).
/// Accepts a leading '+', "nan" and "inf" (callers reject those with a better message);
/// a value too small for a double becomes +-0, one too large is TooLarge.
NumberParse parse_double(std::string_view token, double& out);

/// Parses the whole token as a decimal integer (leading '+' allowed); false when the token
/// is not an integer or does not fit in 64 bits.
bool parse_int64(std::string_view token, std::int64_t& out);

/// The message for a token that parse_double refused: "cannot read 'abc' as a number" or
/// "number '1e999' is too large for a double".
std::string number_problem(std::string_view token, NumberParse status);

// ---- text ---------------------------------------------------------------------------

/// Text with a UTF-8 byte order mark removed (some Windows tools write one).
std::string_view skip_bom(std::string_view text);

/// Rejects bytes that never occur in a text mesh file (control bytes other than
/// whitespace), so that binary garbage gets "not a text file" rather than a confusing
/// parse error. `first_line` is the line number of text[0].
void require_text(const std::string& path, std::string_view text, int first_line = 1);

/// True for the whitespace that separates tokens: space, \t, \r, \v, \f (not \n).
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// The lines of a text, one at a time.
class LineReader {
 public:
  explicit LineReader(std::string_view text, int first_line = 1)
      : text_(text), number_(first_line - 1) {}

  /// Moves to the next line; false (and no current line) at the end of the text.
  bool next();
  /// 1-based number of the current line.
  int number() const { return number_; }
  /// The current line without its '\n'.
  std::string_view line() const { return line_; }
  /// True when the text ends inside the current line (no '\n'): a likely truncation.
  bool unterminated() const { return unterminated_; }
  /// Offset just past the current line and its '\n'.
  std::size_t end_offset() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_;
  std::string_view line_;
  bool unterminated_ = false;
};

/// Splits a line into whitespace-separated tokens (cleared first). With `hash_comments`,
/// everything from a '#' on is a comment (OBJ, OFF).
void split_tokens(std::string_view line, std::vector<std::string_view>& tokens, bool hash_comments);

/// Whitespace-separated tokens of a text regardless of line breaks (ASCII PLY data, ASCII
/// STL), with the line number of the last token for messages.
class TokenStream {
 public:
  explicit TokenStream(std::string_view text, int first_line = 1) : text_(text), line_(first_line) {}

  /// The next token, or an empty view at the end of the text.
  std::string_view next();
  /// Line of the token returned last (or of the end of the text).
  int line() const { return line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_;
};

/// Case-insensitive ASCII comparison (STL keywords, file extensions).
bool iequals(std::string_view a, std::string_view b);

}  // namespace mrfmesh::io
