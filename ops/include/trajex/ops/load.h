#pragma once

// Opening takes and guarding outputs: the first and last steps of every operation.

#include <string>
#include <vector>

#include "trajex/core/io/formats.h"
#include "trajex/core/io/take.h"
#include "trajex/core/trajectories.h"

namespace trajex::ops {

struct LoadRequest {
  std::string file;                      // a take in any registered format
  std::string skeleton;                  // the ASF of an AMC take; empty: the one beside it
  double fps = core::io::kCmuFrameRate;  // of AMC takes, which store none
  // ChannelsOnly for what reads only the skeleton, the timing and the raw channels (info).
  core::Decoding decoding = core::Decoding::Full;
};

// Throws core::InputError naming the file (and line) or the option.
core::io::Take load(const LoadRequest& request);

// Memory an operation on `take` may hold at once, in bytes: its channels and decoded rotations,
// and the copies of every joint's trajectories that filtering, IK and placement keep (input,
// targets, planted goals, result, placed copy, report buffers). load() and compose() refuse
// takes and scenes above core::memoryBudget() with it.
double workingSetBytes(const core::io::Take& take);

// World positions of every joint on every frame.
core::Trajectories positions(const core::io::Take& take);
std::vector<std::string> jointNames(const core::Skeleton& skeleton);

// An output an operation is asked to write: the path, what it holds and the option that named it.
struct Output {
  std::string path;
  core::io::OutputKind kind;
  std::string option;
};

// The outputs of a trajectories file named by `option`: the file and, for a NumPy array, the
// joint names written beside it (core/io/trajectories_file.h).
std::vector<Output> trajectoriesOutputs(const std::string& path, const std::string& option);

// Before anything is computed: every output has an extension a writer of its kind writes, none
// is one of the inputs, and no two are the same file. InputError naming the option otherwise.
void checkOutputs(const std::vector<Output>& outputs, const std::vector<std::string>& inputs);
// A name users gave (a scene character's, a segment's) as one file name inside an output
// folder: path separators, control characters and bytes a shell or another system reads
// specially become '_', as does a leading dot; an empty name is "_". Never "." or "..".
std::string safeFileName(const std::string& name);

// The files a take was read from.
std::vector<std::string> inputsOf(const core::io::Take& take);

}  // namespace trajex::ops
