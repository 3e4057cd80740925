#pragma once

// Output files appear whole or not at all: content goes to a temporary file in the same
// folder, which is renamed over the destination on commit() and removed otherwise.

#include <fstream>
#include <string>
#include <string_view>

namespace trajex::core::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws InputError when the folder is not writable
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary file unless committed

  std::ofstream& stream() { return out_; }
  void commit();  // flushes, closes and renames; throws InputError on failure

 private:
  std::string path_;
  std::string temp_;
  std::ofstream out_;
  bool committed_ = false;
};

void writeFileAtomically(const std::string& path, std::string_view content);

}  // namespace trajex::core::io
