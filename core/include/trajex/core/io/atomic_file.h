#pragma once

// Output files appear whole or not at all, and only what trajex may replace is replaced:
// - a path that does not exist yet, or names a regular file: the content goes to an exclusive
//   temporary file with an unpredictable name in the same folder (created with O_EXCL, so a link
//   planted under that name is never followed), is flushed to disk, and is renamed over the
//   destination on commit(); destroyed uncommitted, or interrupted by SIGINT, SIGTERM or SIGHUP,
//   it leaves nothing behind;
// - a character device (/dev/null, /dev/stdout, a terminal), or a symbolic link to one:
//   written through in place;
// - anything else (a folder, a FIFO, a socket, a block device, a symbolic link): refused with an
//   InputError, before anything is written.

#include <memory>
#include <ostream>
#include <string>
#include <string_view>

namespace trajex::core::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws InputError (see above)
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary file unless committed

  std::ostream& stream();
  // The open file itself (the temporary file, read-write; or the device, write-only), for a
  // writer that seeks or reads back what it wrote, such as a video muxer. Use it or stream(),
  // not both; commit() syncs and renames it as it is.
  int descriptor() const;
  void commit();  // flushes, syncs, closes and renames; throws InputError on failure

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

void writeFileAtomically(const std::string& path, std::string_view content);

}  // namespace trajex::core::io
