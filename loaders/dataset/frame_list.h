// Frame lists and the choice of frames a run scores (`--frames`, docs/cli.md).
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "core/frame.h"

namespace posebench {

class Dataset;

// A list of "SSSS/FFFFFF" lines (image_sets/keyframe.txt or a user's subset); blank lines are
// skipped; anything else is an InputError naming the line.
std::vector<FrameId> ReadFrameList(std::istream& in, const std::string& source);
std::vector<FrameId> ReadFrameList(const std::string& path);

// `--frames all`: every frame of every sequence of the dataset's default frames, from the first
// present frame number up to the first absent one (YCB-Video numbers frames 1, 2, ...).
std::vector<FrameId> AllFrames(const Dataset& dataset);

// `--frames` of evaluate, predict, ablate and features (and the Python module): "" or "keyframes"
// (the dataset's default frames), "all" (AllFrames) or a frame-list file (ReadFrameList).
// InputError naming the list when it selects no frame.
std::vector<FrameId> SelectFrames(const Dataset& dataset, const std::string& frames);
// The `--frames` value as messages and provenance name it ("" is "keyframes").
std::string FramesLabel(const std::string& frames);

}  // namespace posebench
