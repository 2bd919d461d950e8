#pragma once
// Paths written inside data files (an image's file name in cam<i>/data.csv, a camera's
// intrinsics file in a results folder's cameras.yaml) are relative to the file's own folder and
// must stay inside it: a reader never follows one to an absolute path or up with "..", so a
// dataset or results folder cannot make camnet read (or a later tool write) outside itself.

#include <filesystem>
#include <string>

namespace camnet {

// "" when `relative` is a non-empty relative path with no ".." component (and no root name);
// else what is wrong with it, for the caller's file:line message.
std::string ContainedPathProblem(const std::filesystem::path& relative);

}  // namespace camnet
