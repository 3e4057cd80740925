#include "text.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "trajex/core/io/text_file.h"

namespace trajex::core::io {

namespace {

// The file's size, after checking it is a regular file of at most `limit` bytes.
std::size_t checkedSize(const std::string& path, std::size_t limit, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path, 0, std::string("cannot open the file: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw InputError(path, 0,
                     std::string("is ") +
                         (S_ISDIR(st.st_mode)    ? "a folder"
                          : S_ISFIFO(st.st_mode) ? "a FIFO"
                          : S_ISCHR(st.st_mode)  ? "a character device"
                                                 : "not a regular file") +
                         "; expected " + what + " in a regular file");
  if (static_cast<std::size_t>(st.st_size) > limit)
    throw InputError(path, 0,
                     "is " + std::to_string(st.st_size >> 20) + " MiB; trajex reads " + what +
                         " of at most " + std::to_string(limit >> 20) + " MiB");
  return static_cast<std::size_t>(st.st_size);
}

}  // namespace

std::string readTextFile(const std::string& path, std::size_t limit, const std::string& what) {
  const std::size_t size = checkedSize(path, limit, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, std::string("cannot open the file: ") + std::strerror(errno));
  std::string data(size, '\0');
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (in.gcount() != static_cast<std::streamsize>(data.size()))
    throw InputError(path, 0, "cannot read the file");
  return data;
}

}  // namespace trajex::core::io

namespace trajex::core::io::detail {

std::string readWholeFile(const std::string& path) {
  return readTextFile(path, kMaxTakeBytes, "a take");
}

TextFile::TextFile(const std::string& path, std::size_t limit, const std::string& what)
    : path_(path), limit_(limit), size_(checkedSize(path, limit, what)) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0)
    throw InputError(path, 0, std::string("cannot open the file: ") + std::strerror(errno));
}

TextFile::~TextFile() {
  if (fd_ >= 0) ::close(fd_);
}

void TextFile::append(std::string& out, std::size_t bytes) {
  // No more room than the file has left (and a page to see its end in the same call): a small
  // take read in 1 MiB chunks zeroed and faulted in a megabyte it never filled (0.7 ms of
  // `trajex info` on the bundled walk).
  const std::size_t left = size_ > read_ ? size_ - read_ : 0;
  bytes = std::min(bytes, left + 4096);
  const std::size_t start = out.size();
  out.resize(start + bytes);
  std::size_t got = 0;
  while (got < bytes) {
    const ssize_t n = ::read(fd_, out.data() + start + got, bytes - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      out.resize(start + got);
      throw InputError(path_, 0, std::string("cannot read the file: ") + std::strerror(errno));
    }
    if (n == 0) {
      atEnd_ = true;
      break;
    }
    got += static_cast<std::size_t>(n);
  }
  out.resize(start + got);
  read_ += got;
  // A file that grows while it is read is held to the same limit.
  if (read_ > limit_)
    throw InputError(path_, 0,
                     "grew past " + std::to_string(limit_ >> 20) + " MiB while it was read");
}

void rejectNul(std::string_view text, long linesBefore, const std::string& name,
               const std::string& what) {
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    throw InputError(name, linesBefore + lineOf(text, nul), "binary data (a NUL byte) in " + what);
}

std::string_view skipByteOrderMark(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

long lineOf(std::string_view text, std::size_t pos) {
  pos = std::min(pos, text.size());
  return 1 + static_cast<long>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

std::string quote(std::string_view token) {
  std::string out = "'";
  const std::size_t limit = 40;
  for (std::size_t i = 0; i < token.size() && i < limit; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c < 0x20 || c >= 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (token.size() > limit) out += "...";
  return out + "'";
}

Lexer::Token Lexer::next() {
  if (peeked_) {
    Token t = *peeked_;
    peeked_.reset();
    return t;
  }
  while (pos_ < text_.size() && isSpace(text_[pos_])) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  if (pos_ >= text_.size()) return {std::string_view(), lastTokenLine_};
  lastTokenLine_ = line_;
  const std::size_t start = pos_;
  if (text_[pos_] == '{' || text_[pos_] == '}') {
    ++pos_;
    return {text_.substr(start, 1), line_};
  }
  while (pos_ < text_.size() && !isSpace(text_[pos_]) && text_[pos_] != '{' && text_[pos_] != '}')
    ++pos_;
  return {text_.substr(start, pos_ - start), line_};
}

Lexer::Token Lexer::peek() {
  if (!peeked_) peeked_ = next();
  return *peeked_;
}

double Lexer::number(const char* what) {
  const Token t = next();
  if (t.end()) fail(t.line, std::string("expected ") + what + ", found the end of the file");
  auto v = toDouble(t.text);
  if (!v) fail(t.line, std::string("expected ") + what + ", found " + quote(t.text));
  if (!std::isfinite(*v))
    fail(t.line, std::string("expected ") + what + ", found the non-finite value " + quote(t.text));
  if (std::abs(*v) > kMaxFileValue)
    fail(t.line, std::string("expected ") + what + " of at most " + kMaxFileValueText +
                     " in magnitude, found " + quote(t.text));
  return *v;
}

void Lexer::numbersOnLine(const Token& keyword, double* out, int count) {
  const std::string what = std::to_string(count) + " numbers after " + std::string(keyword.text);
  for (int i = 0; i < count; ++i) {
    const Token t = peek();
    if (t.end() || t.line != keyword.line)
      fail(keyword.line, "expected " + what + ", found " + std::to_string(i));
    out[i] = number(what.c_str());
  }
}

}  // namespace trajex::core::io::detail
