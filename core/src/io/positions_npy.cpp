#include "trajex/core/io/positions_npy.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/formats.h"

namespace trajex::core::io {

namespace {
constexpr std::size_t kAlign = 64;        // NumPy aligns the data to 64 bytes
constexpr std::size_t kPrefixBytes = 10;  // magic (6), version (2), header length (2)
}  // namespace

std::string npyHeader(const std::vector<long long>& shape, const std::string& descr) {
  // The dict exactly as numpy.save writes it (keys sorted, repr of the shape tuple).
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) dict += ", ";
    dict += std::to_string(shape[i]);
  }
  if (shape.size() == 1) dict += ',';
  dict += "), }";
  // NumPy pads with spaces before the final newline so that the data starts at a multiple of 64
  // (a whole 64 more when it already would: its padding is 64 - (prefix + dict + 1) mod 64).
  const std::size_t pad = kAlign - (kPrefixBytes + dict.size() + 1) % kAlign;
  dict.append(pad, ' ');
  dict += '\n';
  if (dict.size() > 0xFFFF) throw std::logic_error("an NPY 1.0 header is at most 65535 bytes");
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(dict.size() & 0xFF);
  out += static_cast<char>(dict.size() >> 8);
  out += dict;
  return out;
}

namespace {

// Frames first … first + count − 1 in C order (frame, joint, axis) as little-endian doubles at
// `at`. Trajectories are stored column by column (frames × 3·joints, column-major); each row's
// columns are a joint's x, y, z in turn, read from lines that stay in cache from one frame to
// the next.
void formatRows(const Trajectories& positions, double scale, int first, int count, char* at) {
  const Eigen::MatrixXd& data = positions.data();
  const int columns = 3 * positions.jointCount();
  for (int f = first; f < first + count; ++f)
    for (int c = 0; c < columns; ++c) {
      auto bits = std::bit_cast<std::uint64_t>(data(f, c) * scale);
      if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap64(bits);
      std::memcpy(at, &bits, sizeof bits);
      at += sizeof bits;
    }
}

std::size_t rowBytes(const Trajectories& positions) {
  return static_cast<std::size_t>(3 * positions.jointCount()) * sizeof(double);
}

}  // namespace

std::string formatPositionsNpy(const Trajectories& positions, const PositionsNpyOptions& options) {
  std::string out = npyHeader({positions.frameCount(), positions.jointCount(), 3});
  const std::size_t start = out.size();
  out.resize(start + static_cast<std::size_t>(positions.frameCount()) * rowBytes(positions));
  formatRows(positions, options.scale, 0, positions.frameCount(), out.data() + start);
  return out;
}

std::string jointNamesPathFor(const std::string& npyPath) {
  const bool npy = extensionOf(npyPath) == ".npy";
  return (npy ? npyPath.substr(0, npyPath.size() - 4) : npyPath) + ".joints.txt";
}

std::string formatJointNames(const std::vector<std::string>& jointNames) {
  std::string out;
  for (const std::string& name : jointNames) {
    if (name.find_first_of("\r\n") != std::string::npos)
      throw std::logic_error("a joint name holds a line break");
    out += name;
    out += '\n';
  }
  return out;
}

void writePositionsNpy(const std::string& npyPath, const std::vector<std::string>& jointNames,
                       const Trajectories& positions, const PositionsNpyOptions& options) {
  if (static_cast<int>(jointNames.size()) != positions.jointCount())
    throw std::logic_error("one joint name per trajectory is needed");
  const std::string names = formatJointNames(jointNames);
  // Both go to their temporary files in full before either is renamed, so a failure to write
  // (a full disk) leaves neither. The array goes out a block of frames at a time from one small
  // buffer: a buffer of its whole size (3.4 MB for CMU 86_01) would be fresh pages to fault in.
  AtomicFile npy(npyPath);
  AtomicFile text(jointNamesPathFor(npyPath));
  const std::string header = npyHeader({positions.frameCount(), positions.jointCount(), 3});
  npy.stream().write(header.data(), static_cast<std::streamsize>(header.size()));
  const std::size_t row = rowBytes(positions);
  const int block = static_cast<int>(std::max<std::size_t>(1, (std::size_t{256} << 10) / row));
  std::string buffer(static_cast<std::size_t>(block) * row, '\0');
  for (int first = 0; first < positions.frameCount() && npy.stream(); first += block) {
    const int count = std::min(block, positions.frameCount() - first);
    formatRows(positions, options.scale, first, count, buffer.data());
    npy.stream().write(buffer.data(), static_cast<std::streamsize>(count * row));
  }
  text.stream().write(names.data(), static_cast<std::streamsize>(names.size()));
  npy.stream().flush();
  text.stream().flush();
  if (npy.stream() && text.stream()) {
    npy.commit();
    text.commit();
    return;
  }
  // One of them failed: commit that one so that it raises its InputError (and removes its
  // temporary file); the other is removed unwritten when it goes out of scope.
  if (!npy.stream()) npy.commit();
  text.commit();
}

}  // namespace trajex::core::io
