#include "idcal/core/input_limits.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "idcal/core/error.h"

namespace idcal {

std::string ReadTextFile(const std::string& path, std::size_t max_bytes, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status)) throw InputError(path, 0, "", "is a directory, not a " + what);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, 0, "", "cannot open file");
  if (fs::is_regular_file(status)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > max_bytes) {
      throw InputError(path, 0, "", "a " + what + " of " + std::to_string(size) +
                                        " bytes (limit " + std::to_string(max_bytes) + ")");
    }
  }
  // Read at most max_bytes + 1 (a pipe or a file that grows has no size to check first).
  std::string text(max_bytes + 1 <= (1u << 16) ? max_bytes + 1 : (1u << 16), '\0');
  std::string out;
  while (file) {
    file.read(&text[0], static_cast<std::streamsize>(text.size()));
    out.append(text.data(), static_cast<std::size_t>(file.gcount()));
    if (out.size() > max_bytes) {
      throw InputError(path, 0, "", "a " + what + " of more than " + std::to_string(max_bytes) +
                                        " bytes (the limit)");
    }
  }
  if (file.bad()) throw InputError(path, 0, "", "cannot read file");
  return out;
}

void CheckTableLine(const std::string& source, int line, std::size_t bytes, std::size_t fields) {
  if (bytes > kMaxTableLineBytes) {
    throw InputError(source, line, "", "a line of " + std::to_string(bytes) + " bytes (limit " +
                                           std::to_string(kMaxTableLineBytes) + ")");
  }
  if (fields > kMaxTableColumns) {
    throw InputError(source, line, "", std::to_string(fields) + " fields (limit " +
                                           std::to_string(kMaxTableColumns) + ")");
  }
}

bool ReadTableLine(std::istream& in, const std::string& source, int line_number, std::string* line) {
  line->clear();
  std::streambuf* buffer = in.rdbuf();
  if (buffer == nullptr || !in.good()) return false;
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return !line->empty();
    }
    if (c == '\n') return true;
    if (line->size() >= kMaxTableLineBytes) {
      throw InputError(source, line_number, "", "a line of more than " +
                                                    std::to_string(kMaxTableLineBytes) +
                                                    " bytes (the limit)");
    }
    line->push_back(static_cast<char>(c));
  }
}

}  // namespace idcal
