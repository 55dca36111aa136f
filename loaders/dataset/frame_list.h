// Frame lists and the choice of frames a run scores (`--frames`, docs/cli.md).
#pragma once

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "core/frame.h"

namespace posebench {

class Dataset;

// A list of "SSSS/FFFFFF" lines (image_sets/keyframe.txt or a user's subset); blank lines are
// skipped; anything else is an InputError naming the line.
std::vector<FrameId> ReadFrameList(std::istream& in, const std::string& source);
std::vector<FrameId> ReadFrameList(const std::string& path);

// `--frames all`: every frame present (Dataset::FrameNumbers) in every sequence of the dataset's
// default frames, whatever number a sequence starts at. Nothing is dropped silently: each
// sequence whose numbers have gaps, and each that has no frame at all, gets one line in `*notes`
// (when not null) saying how many frames are missing and where ("sequence 0048: 4 frames
// missing between 000001 and 000030: 000011-000014"); its present frames are kept.
std::vector<FrameId> AllFrames(const Dataset& dataset, std::vector<std::string>* notes = nullptr);

// `--frames` of evaluate, predict, ablate and features (and the Python module): "" or "keyframes"
// (the dataset's default frames), "all" (AllFrames) or a frame-list file (ReadFrameList).
// AllFrames' notes go to `report` ("--frames all: sequence ...", one line each) when not null.
// InputError naming the list when it selects no frame.
std::vector<FrameId> SelectFrames(const Dataset& dataset, const std::string& frames,
                                  std::ostream* report = nullptr);
// The `--frames` value as messages and provenance name it ("" is "keyframes").
std::string FramesLabel(const std::string& frames);

}  // namespace posebench
